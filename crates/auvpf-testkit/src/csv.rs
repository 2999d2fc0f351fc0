//! A small reader for the CSV files the CLI writes (a header of names, rows of numbers
//! or text; no quoting).

use std::path::Path;

/// A CSV table: its header and its rows as text cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses `text`; panics on a row whose cell count differs from the header's (a test
    /// wants to know).
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows: Vec<Vec<String>> = lines
            .filter(|l| !l.is_empty())
            .map(|l| l.split(',').map(str::to_owned).collect())
            .collect();
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(
                r.len(),
                header.len(),
                "row {} has {} cells under a header of {}",
                i + 1,
                r.len(),
                header.len()
            );
        }
        Self { header, rows }
    }

    /// Reads and parses the file at `path`.
    pub fn read(path: &Path) -> Self {
        Self::parse(
            &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )
    }

    /// The index of column `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Column `name` as numbers (an empty cell is NaN); panics if it is missing or a
    /// cell is not a number.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .index(name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows
            .iter()
            .map(|r| {
                if r[i].is_empty() {
                    f64::NAN
                } else {
                    r[i].parse()
                        .unwrap_or_else(|_| panic!("{name}: {:?} is not a number", r[i]))
                }
            })
            .collect()
    }

    /// Column `name` as text.
    pub fn text(&self, name: &str) -> Vec<&str> {
        let i = self
            .index(name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[i].as_str()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_and_refuses_short_rows() {
        let t = Table::parse("t,z,status\n0,1.5,ok\n0.1,,failed\n");
        assert_eq!(t.column("t"), [0.0, 0.1]);
        assert!(t.column("z")[1].is_nan());
        assert_eq!(t.text("status"), ["ok", "failed"]);
        let short = std::panic::catch_unwind(|| Table::parse("a,b\n1\n"));
        assert!(short.is_err());
    }
}
