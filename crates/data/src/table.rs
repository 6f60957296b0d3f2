//! Tables of named columns, for information visualization (scatterplots, parallel coordinates).

/// One column: numbers, or category indices with their names.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Column name.
    pub name: String,
    /// Values; for a categorical column, the index of each row's category.
    pub values: Vec<f32>,
    /// Smallest finite value (NaN when none).
    pub min: f32,
    /// Largest finite value (NaN when none).
    pub max: f32,
    /// Category names, for categorical columns.
    pub categories: Option<Vec<String>>,
}

impl Column {
    /// A numeric column; min and max are computed over finite values.
    pub fn numeric(name: impl Into<String>, values: Vec<f32>) -> Column {
        let (min, max) =
            values
                .iter()
                .filter(|v| v.is_finite())
                .fold((f32::NAN, f32::NAN), |(lo, hi), &v| {
                    (
                        if lo.is_nan() { v } else { lo.min(v) },
                        if hi.is_nan() { v } else { hi.max(v) },
                    )
                });
        Column {
            name: name.into(),
            values,
            min,
            max,
            categories: None,
        }
    }

    /// A categorical column from text labels; categories are numbered in order of appearance.
    pub fn categorical<S: AsRef<str>>(name: impl Into<String>, labels: &[S]) -> Column {
        let mut names: Vec<String> = Vec::new();
        let values = labels
            .iter()
            .map(|l| {
                let l = l.as_ref();
                let i = names.iter().position(|n| n == l).unwrap_or_else(|| {
                    names.push(l.to_string());
                    names.len() - 1
                });
                i as f32
            })
            .collect();
        let mut c = Column::numeric(name, values);
        c.categories = Some(names);
        c
    }

    /// Whether the column holds categories.
    pub fn is_categorical(&self) -> bool {
        self.categories.is_some()
    }
}

/// A table: columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The columns.
    pub columns: Vec<Column>,
}

impl Table {
    /// A table from columns; `None` when their lengths differ.
    pub fn new(columns: Vec<Column>) -> Option<Table> {
        let n = columns.first().map_or(0, |c| c.values.len());
        columns
            .iter()
            .all(|c| c.values.len() == n)
            .then_some(Table { columns })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_and_ranges() {
        let t = Table::new(vec![
            Column::numeric("x", vec![3.0, f32::NAN, -1.0]),
            Column::categorical("class", &["a", "b", "a"]),
        ])
        .unwrap();
        assert_eq!(t.rows(), 3);
        let x = t.column("x").unwrap();
        assert_eq!((x.min, x.max), (-1.0, 3.0));
        let c = t.column("class").unwrap();
        assert!(c.is_categorical());
        assert_eq!(c.values, vec![0.0, 1.0, 0.0]);
        assert!(Table::new(vec![
            Column::numeric("a", vec![1.0]),
            Column::numeric("b", vec![])
        ])
        .is_none());
    }
}
