//! Recording sinks: CSV (streamed, shortest round-trip floats), memory, or nothing.

use std::io::{self, Write};

/// Where recorded samples go.
pub trait Sink {
    /// Called once with the column names before any row.
    fn begin(&mut self, columns: &[&'static str]) -> io::Result<()>;
    /// One recorded sample, in column order. A row whose cell count differs from the
    /// header's is refused with [`io::ErrorKind::InvalidData`] by the sinks that keep
    /// rows ([`CsvSink`], [`MemorySink`]): nothing of it is written.
    fn row(&mut self, values: &[f64]) -> io::Result<()>;
    /// Called once after the last row.
    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Passes every row on to `inner` and tells `on_row` the row's time (its first value,
/// `t`): a progress bar, say.
pub struct Observed<S, F> {
    /// The sink the rows go to.
    pub inner: S,
    /// Called with t (s) before each row is passed on.
    pub on_row: F,
}

impl<S: Sink, F: FnMut(f64)> Sink for Observed<S, F> {
    fn begin(&mut self, columns: &[&'static str]) -> io::Result<()> {
        self.inner.begin(columns)
    }
    fn row(&mut self, values: &[f64]) -> io::Result<()> {
        (self.on_row)(values.first().copied().unwrap_or(0.0));
        self.inner.row(values)
    }
    fn finish(&mut self) -> io::Result<()> {
        self.inner.finish()
    }
}

/// Discards everything (metrics-only runs, sweeps).
#[derive(Debug, Default, Clone, Copy)]
pub struct NullSink;

impl Sink for NullSink {
    fn begin(&mut self, _: &[&'static str]) -> io::Result<()> {
        Ok(())
    }
    fn row(&mut self, _: &[f64]) -> io::Result<()> {
        Ok(())
    }
}

/// Writes CSV with a header row; floats in shortest round-trip form (`ryu`).
pub struct CsvSink<W: Write> {
    out: W,
    buf: ryu::Buffer,
    /// The header's column count (None before [`Sink::begin`]).
    columns: Option<usize>,
}

/// Checks that a row of `cells` values fits a header of `columns` (issue 20, item 1: a
/// row short of its header shifted every later column for every reader).
fn check_row(columns: Option<usize>, cells: usize) -> io::Result<()> {
    match columns {
        Some(n) if n == cells => Ok(()),
        Some(n) => Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("a row of {cells} cells under a header of {n} columns (a bug: nothing of the row was written)"),
        )),
        None => Err(io::Error::new(
            io::ErrorKind::InvalidData,
            "a row before the header (a bug: nothing of the row was written)",
        )),
    }
}

impl<W: Write> CsvSink<W> {
    /// Wraps a writer (give it a `BufWriter` for files).
    pub fn new(out: W) -> Self {
        Self {
            out,
            buf: ryu::Buffer::new(),
            columns: None,
        }
    }

    /// The writer back.
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<W: Write> Sink for CsvSink<W> {
    fn begin(&mut self, columns: &[&'static str]) -> io::Result<()> {
        self.columns = Some(columns.len());
        writeln!(self.out, "{}", columns.join(","))
    }

    fn row(&mut self, values: &[f64]) -> io::Result<()> {
        check_row(self.columns, values.len())?;
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            self.out.write_all(self.buf.format(*v).as_bytes())?;
        }
        self.out.write_all(b"\n")
    }

    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// Keeps every recorded sample in memory (tests, plots, small runs).
#[derive(Debug, Default, Clone)]
pub struct MemorySink {
    /// Column names.
    pub columns: Vec<&'static str>,
    /// Row-major values.
    pub data: Vec<f64>,
}

impl MemorySink {
    /// Number of rows.
    pub fn len(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| *c == name)?;
        Some(self.data.chunks(self.columns.len()).map(|r| r[i]).collect())
    }
}

impl Sink for MemorySink {
    fn begin(&mut self, columns: &[&'static str]) -> io::Result<()> {
        self.columns = columns.to_vec();
        Ok(())
    }
    fn row(&mut self, values: &[f64]) -> io::Result<()> {
        check_row(Some(self.columns.len()), values.len())?;
        self.data.extend_from_slice(values);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_exactly() {
        let mut s = CsvSink::new(Vec::new());
        s.begin(&["a", "b"]).unwrap();
        let vals = [0.1 + 0.2, -1.0 / 3.0];
        s.row(&vals).unwrap();
        let text = String::from_utf8(s.into_inner()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("a,b"));
        let parsed: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(parsed, vals);
        assert_eq!(
            text.lines().nth(1),
            Some("0.30000000000000004,-0.3333333333333333")
        );
    }

    /// Issue 20, item 1: every row of `trajectory.csv` had 29 cells under a 35-column
    /// header and the run said ok. A sink now refuses such a row and writes none of it.
    #[test]
    fn a_row_of_another_length_than_the_header_is_refused() {
        let mut s = CsvSink::new(Vec::new());
        assert!(s.row(&[1.0]).is_err(), "a row before the header");
        s.begin(&["a", "b", "c"]).unwrap();
        for bad in [&[1.0, 2.0][..], &[1.0, 2.0, 3.0, 4.0], &[]] {
            let e = s.row(bad).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::InvalidData);
            assert!(e.to_string().contains("under a header of 3 columns"), "{e}");
        }
        s.row(&[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(
            String::from_utf8(s.into_inner()).unwrap(),
            "a,b,c\n1.0,2.0,3.0\n"
        );
        let mut m = MemorySink::default();
        m.begin(&["a", "b"]).unwrap();
        assert!(m.row(&[1.0]).is_err());
        m.row(&[1.0, 2.0]).unwrap();
        assert_eq!(m.len(), 1);
    }
}
