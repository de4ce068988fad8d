//! The published data the cases are compared with (assets/refdata, embedded at build time so the
//! report needs nothing beside the binary): CSV with `#` comment lines and one header row.

use anyhow::{bail, Context, Result};

/// A numeric table: named columns, rows of values.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let mut lines = text.lines().map(str::trim).filter(|line| !line.is_empty() && !line.starts_with('#'));
        let header = lines.next().with_context(|| format!("{origin}: no header row"))?;
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_owned()).collect();
        let mut rows = Vec::new();
        for (index, line) in lines.enumerate() {
            let row: Vec<f64> = line
                .split(',')
                .map(|cell| cell.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .with_context(|| format!("{origin}: data row {}: `{line}` is not all numbers", index + 1))?;
            if row.len() != columns.len() {
                bail!("{origin}: data row {} has {} values for {} columns", index + 1, row.len(), columns.len());
            }
            rows.push(row);
        }
        Ok(Self { columns, rows })
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Result<Vec<f64>> {
        let index = self.columns.iter().position(|c| c == name).with_context(|| format!("no column `{name}`"))?;
        Ok(self.rows.iter().map(|row| row[index]).collect())
    }

    /// (x, y) pairs of two columns.
    pub fn pairs(&self, x: &str, y: &str) -> Result<Vec<(f64, f64)>> {
        Ok(self.column(x)?.into_iter().zip(self.column(y)?).collect())
    }
}

macro_rules! embedded {
    ($name:ident, $file:literal, $doc:literal) => {
        #[doc = $doc]
        pub fn $name() -> Table {
            Table::parse(include_str!(concat!("../../assets/refdata/", $file)), $file).expect(concat!(
                "assets/refdata/",
                $file,
                " parses (checked by the tests)"
            ))
        }
    };
}

embedded!(martin_moyce_front, "mm1952_front_n2_2.csv", "Martin & Moyce 1952 Table 2: columns T, Z.");
embedded!(martin_moyce_height, "mm1952_height_n2_2.csv", "Martin & Moyce 1952 Table 6: columns tau, H.");
embedded!(koshizuka_oka_front, "koshizuka_oka_1996_front.csv", "Koshizuka & Oka 1996: columns T, Z.");
embedded!(
    morris_poiseuille,
    "morris1997_poiseuille_couette.csv",
    "Morris et al. 1997 start-up flows: columns t_s, y_m, vx_poiseuille, vx_couette."
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_table_parses_with_its_columns() {
        assert_eq!(martin_moyce_front().columns, ["T", "Z"]);
        assert_eq!(martin_moyce_height().columns, ["tau", "H"]);
        assert_eq!(koshizuka_oka_front().columns, ["T", "Z"]);
        let morris = morris_poiseuille();
        assert_eq!(morris.columns, ["t_s", "y_m", "vx_poiseuille", "vx_couette"]);
        assert_eq!(morris.rows.len(), 84);
        assert_eq!(martin_moyce_front().pairs("T", "Z").unwrap()[0], (0.41, 1.11));
    }

    #[test]
    fn malformed_tables_are_refused_with_the_row() {
        let e = Table::parse("# c\nT,Z\n1,2\n3,x\n", "t.csv").unwrap_err();
        assert!(format!("{e:#}").contains("t.csv: data row 2"), "{e:#}");
        let e = Table::parse("T,Z\n1,2,3\n", "t.csv").unwrap_err();
        assert!(e.to_string().contains("3 values for 2 columns"), "{e}");
        assert!(Table::parse("# only\n", "t.csv").is_err());
    }
}
