//! `runs.parquet` (feature `parquet`): the rows of `runs.csv` as one Parquet file with
//! the same columns and types, for campaigns too big for CSV tools.
//!
//! Columns, in `runs.csv` order: `index` INT64; `controller` UTF8 (with `--controllers`);
//! one column per varied key, typed as its values (DOUBLE, INT64, BOOLEAN or UTF8);
//! `status` UTF8; `error` UTF8, null when the run is ok; every metric DOUBLE, null where
//! the CSV cell is empty. Floats are the CSV's shortest round-trip values read back, so
//! the two files hold the same numbers bit for bit. Written from the finished `runs.csv`
//! in row groups of [`ROW_GROUP`] rows (memory does not grow with the run count), Snappy
//! compressed.

#[cfg(not(feature = "parquet"))]
use {super::error::SweepError, super::plan::Plan, crate::integrity::DirWriter, std::path::Path};

/// Rows per Parquet row group.
#[cfg(feature = "parquet")]
pub const ROW_GROUP: usize = 16_384;

#[cfg(not(feature = "parquet"))]
pub(crate) fn write_parquet(
    _plan: &Plan,
    _rows: &Path,
    _unit: &mut DirWriter,
) -> Result<(), SweepError> {
    Err(SweepError::option(
        "--format",
        "parquet output needs auvpf built with the `parquet` feature",
    ))
}

#[cfg(feature = "parquet")]
pub(crate) use imp::write_parquet;

#[cfg(feature = "parquet")]
mod imp {
    use crate::integrity::io_err;
    use crate::integrity::DirWriter;
    use crate::sweep::columnar::ROW_GROUP;
    use crate::sweep::csv::Layout;
    use crate::sweep::error::SweepError;
    use crate::sweep::plan::ColumnType;
    use crate::sweep::plan::Plan;
    use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical};
    use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;
    use std::io::{BufRead, BufReader};
    use std::path::Path;
    use std::sync::Arc;

    /// One column: its cells of the current row group.
    enum Column {
        Int(Vec<i64>),
        Float {
            values: Vec<f64>,
            defs: Vec<i16>,
        },
        Bool(Vec<bool>),
        Text {
            values: Vec<ByteArray>,
            defs: Option<Vec<i16>>,
        },
    }

    struct Spec {
        name: String,
        ty: ColumnType,
        optional: bool,
    }

    fn columns(plan: &Plan, layout: &Layout) -> Vec<Spec> {
        let spec = |name: &str, ty, optional| Spec {
            name: name.to_string(),
            ty,
            optional,
        };
        let mut cols = vec![spec("index", ColumnType::Integer, false)];
        if layout.controller {
            cols.push(spec("controller", ColumnType::Text, false));
        }
        for (k, ty) in plan.keys().iter().zip(plan.key_types()) {
            cols.push(spec(k, ty, false));
        }
        cols.push(spec("status", ColumnType::Text, false));
        cols.push(spec("error", ColumnType::Text, true));
        for m in &layout.metrics {
            cols.push(spec(m, ColumnType::Float, true));
        }
        cols
    }

    fn schema(cols: &[Spec]) -> parquet::errors::Result<Type> {
        let fields = cols
            .iter()
            .map(|c| {
                let (physical, logical) = match c.ty {
                    ColumnType::Float => (Physical::DOUBLE, None),
                    ColumnType::Integer => (Physical::INT64, None),
                    ColumnType::Boolean => (Physical::BOOLEAN, None),
                    ColumnType::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
                };
                let rep = if c.optional {
                    Repetition::OPTIONAL
                } else {
                    Repetition::REQUIRED
                };
                Type::primitive_type_builder(&c.name, physical)
                    .with_repetition(rep)
                    .with_logical_type(logical)
                    .build()
                    .map(Arc::new)
            })
            .collect::<parquet::errors::Result<Vec<_>>>()?;
        Type::group_type_builder("runs").with_fields(fields).build()
    }

    fn empty(c: &Spec) -> Column {
        match (c.ty, c.optional) {
            (ColumnType::Integer, _) => Column::Int(Vec::new()),
            (ColumnType::Float, _) => Column::Float {
                values: Vec::new(),
                defs: Vec::new(),
            },
            (ColumnType::Boolean, _) => Column::Bool(Vec::new()),
            (ColumnType::Text, opt) => Column::Text {
                values: Vec::new(),
                defs: opt.then(Vec::new),
            },
        }
    }

    fn push(col: &mut Column, cell: &str) -> Result<(), String> {
        match col {
            Column::Int(v) => v.push(cell.parse().map_err(|_| format!("bad integer `{cell}`"))?),
            Column::Float { values, defs } => {
                if cell.is_empty() {
                    defs.push(0);
                } else {
                    values.push(cell.parse().map_err(|_| format!("bad number `{cell}`"))?);
                    defs.push(1);
                }
            }
            Column::Bool(v) => v.push(match cell {
                "true" => true,
                "false" => false,
                _ => return Err(format!("bad boolean `{cell}`")),
            }),
            Column::Text { values, defs } => match defs {
                Some(d) if cell.is_empty() => d.push(0),
                Some(d) => {
                    d.push(1);
                    values.push(ByteArray::from(cell));
                }
                None => values.push(ByteArray::from(cell)),
            },
        }
        Ok(())
    }

    fn clear(col: &mut Column) {
        match col {
            Column::Int(v) => v.clear(),
            Column::Float { values, defs } => {
                values.clear();
                defs.clear();
            }
            Column::Bool(v) => v.clear(),
            Column::Text { values, defs } => {
                values.clear();
                if let Some(d) = defs {
                    d.clear();
                }
            }
        }
    }

    type Out<'a> = SerializedFileWriter<&'a mut crate::integrity::TempFile>;

    fn flush_group(w: &mut Out<'_>, cols: &mut [Column]) -> parquet::errors::Result<()> {
        let mut rg = w.next_row_group()?;
        let mut i = 0;
        while let Some(mut cw) = rg.next_column()? {
            match &cols[i] {
                Column::Int(v) => {
                    cw.typed::<Int64Type>().write_batch(v, None, None)?;
                }
                Column::Float { values, defs } => {
                    cw.typed::<DoubleType>()
                        .write_batch(values, Some(defs), None)?;
                }
                Column::Bool(v) => {
                    cw.typed::<BoolType>().write_batch(v, None, None)?;
                }
                Column::Text { values, defs } => {
                    cw.typed::<ByteArrayType>()
                        .write_batch(values, defs.as_deref(), None)?;
                }
            }
            cw.close()?;
            i += 1;
        }
        rg.close()?;
        cols.iter_mut().for_each(clear);
        Ok(())
    }

    /// Writes `runs.parquet` from the finished rows at `rows` into the unit.
    pub(crate) fn write_parquet(
        plan: &Plan,
        rows: &Path,
        unit: &mut DirWriter,
    ) -> Result<(), SweepError> {
        let layout = Layout::of(plan);
        let specs = columns(plan, &layout);
        let mut tmp = unit.create("runs.parquet")?;
        let tmp_path = tmp.path().to_path_buf();
        let pq = |e: parquet::errors::ParquetError| match e {
            parquet::errors::ParquetError::External(inner) => {
                match inner.downcast::<std::io::Error>() {
                    Ok(io) => SweepError::Output(io_err(&tmp_path)(*io)),
                    Err(other) => {
                        SweepError::Output(io_err(&tmp_path)(std::io::Error::other(other)))
                    }
                }
            }
            other => SweepError::Output(io_err(&tmp_path)(std::io::Error::other(other))),
        };
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_created_by(format!("auvpf {}", env!("CARGO_PKG_VERSION")))
            .build();
        let schema = Arc::new(schema(&specs).map_err(pq)?);
        {
            let mut w = SerializedFileWriter::new(&mut tmp, schema, Arc::new(props)).map_err(pq)?;
            let mut cols: Vec<Column> = specs.iter().map(empty).collect();
            let file = std::fs::File::open(rows).map_err(io_err(rows))?;
            let mut lines = BufReader::with_capacity(1 << 16, file).lines();
            let _header = lines.next();
            let mut in_group = 0;
            for (n, line) in lines.enumerate() {
                let line = line.map_err(io_err(rows))?;
                let cells: Vec<&str> = line.split(',').collect();
                let bad = |reason: String| SweepError::Corrupt {
                    path: rows.to_path_buf(),
                    reason: format!("line {}: {reason}", n + 2),
                };
                if cells.len() != cols.len() {
                    return Err(bad(format!(
                        "{} cells, expected {}",
                        cells.len(),
                        cols.len()
                    )));
                }
                for (col, cell) in cols.iter_mut().zip(&cells) {
                    push(col, cell).map_err(bad)?;
                }
                in_group += 1;
                if in_group == ROW_GROUP {
                    flush_group(&mut w, &mut cols).map_err(pq)?;
                    in_group = 0;
                }
            }
            if in_group > 0 {
                flush_group(&mut w, &mut cols).map_err(pq)?;
            }
            w.close().map_err(pq)?;
        }
        unit.persist(tmp)?;
        Ok(())
    }
}
