//! Delimited text tables (comma, semicolon or tab separated) read into rows that remember their
//! line numbers, so that every later complaint about a value can point at its line.

use super::error::ConvertError;

/// One non-comment line of a table, its fields trimmed of surrounding blanks.
pub(super) struct Row {
    /// 1-based line number in the source text.
    pub line: usize,
    /// The fields in file order.
    pub fields: Vec<String>,
}

/// A delimited table: the `#` comment lines in front of the data (OpenRocket writes its column
/// header there) and the data rows after it.
pub(super) struct Table<'a> {
    source: &'a str,
    decimal_comma: bool,
    /// `#` lines before the first row, the `#` removed, split at the table's delimiter.
    pub leading_comments: Vec<Row>,
    /// Every non-blank, non-comment line.
    pub rows: Vec<Row>,
}

impl<'a> Table<'a> {
    /// Splits `text` into rows.
    ///
    /// The delimiter is sniffed from the first non-comment line: a semicolon if it has one (a semicolon
    /// is never a decimal mark), else a tab if it has one, else a comma. With a semicolon or tab
    /// delimiter a field such as `3,25` is read as 3.25, as European spreadsheets write it.
    /// Lines whose first non-blank character is `#` are comments wherever they stand.
    pub fn read(text: &str, source: &'a str) -> Result<Self, ConvertError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let is_comment = |line: &str| line.trim_start().starts_with('#');
        let sample = text
            .lines()
            .find(|line| !line.trim().is_empty() && !is_comment(line))
            .unwrap_or("");
        let delimiter = if sample.contains(';') {
            b';'
        } else if sample.contains('\t') {
            b'\t'
        } else {
            b','
        };
        let split = |body: &str| -> Vec<String> {
            body.split(char::from(delimiter))
                .map(|field| field.trim().to_owned())
                .collect()
        };

        // Each line is read on its own, so that line numbers are exact and a stray quote in one
        // line cannot swallow the lines after it (a quoted field cannot span lines).
        let mut leading_comments = Vec::new();
        let mut rows = Vec::new();
        for (index, text_line) in text.lines().enumerate() {
            let line = index + 1;
            if is_comment(text_line) {
                if rows.is_empty() {
                    let body = text_line.trim_start().trim_start_matches('#');
                    leading_comments.push(Row {
                        line,
                        fields: split(body),
                    });
                }
                continue;
            }
            if text_line.trim().is_empty() {
                continue;
            }
            // Only a quoted field needs the CSV reader (building one costs ~20 µs per line).
            // A row of empty fields (`,,`, a workbook range's blank spare rows) is blank.
            if !text_line.contains('"') {
                let fields = split(text_line);
                if fields.iter().any(|f| !f.is_empty()) {
                    rows.push(Row { line, fields });
                }
                continue;
            }
            let mut reader = csv::ReaderBuilder::new()
                .delimiter(delimiter)
                .has_headers(false)
                .trim(csv::Trim::All)
                .from_reader(text_line.as_bytes());
            let record = reader.records().next().transpose().map_err(|error| {
                ConvertError::syntax(source, Some(line), format!("unreadable CSV: {error}"))
            })?;
            let fields: Vec<String> = record
                .iter()
                .flat_map(|record| record.iter())
                .map(str::to_owned)
                .collect();
            if fields.iter().any(|f| !f.is_empty()) {
                rows.push(Row { line, fields });
            }
        }
        Ok(Self {
            source,
            decimal_comma: delimiter != b',',
            leading_comments,
            rows,
        })
    }

    /// The name errors should give for this table's file.
    pub fn source(&self) -> &'a str {
        self.source
    }

    /// Whether the row's first field reads as a number: a row that does not is a header.
    pub fn starts_with_number(&self, row: &Row) -> bool {
        row.fields
            .first()
            .is_some_and(|field| self.parse(field).is_some())
    }

    /// The field at `index` as a finite number; `what` names the quantity for the message.
    pub fn number(&self, row: &Row, index: usize, what: &str) -> Result<f64, ConvertError> {
        let field = self.field(row, index, what)?;
        match self.parse(field) {
            Some(value) if value.is_finite() => Ok(value),
            Some(_) => Err(ConvertError::value(
                self.source,
                Some(row.line),
                format!("{what} is {field:?}, not a finite number"),
            )),
            None => Err(ConvertError::syntax(
                self.source,
                Some(row.line),
                format!("expected a number for {what}, found {field:?}"),
            )),
        }
    }

    /// The field at `index` as a finite number, or `None` when it is empty or `NaN` (how
    /// OpenRocket writes a quantity that is undefined at that instant).
    pub fn optional_number(
        &self,
        row: &Row,
        index: usize,
        what: &str,
    ) -> Result<Option<f64>, ConvertError> {
        let field = self.field(row, index, what)?;
        if field.is_empty() || field.eq_ignore_ascii_case("nan") {
            Ok(None)
        } else {
            self.number(row, index, what).map(Some)
        }
    }

    fn field<'r>(&self, row: &'r Row, index: usize, what: &str) -> Result<&'r str, ConvertError> {
        row.fields.get(index).map(String::as_str).ok_or_else(|| {
            ConvertError::syntax(
                self.source,
                Some(row.line),
                format!(
                    "expected {what} in field {}, but the line has {} field(s)",
                    index + 1,
                    row.fields.len()
                ),
            )
        })
    }

    fn parse(&self, field: &str) -> Option<f64> {
        if let Ok(value) = field.parse() {
            return Some(value);
        }
        let decimal_comma =
            self.decimal_comma && !field.contains('.') && field.matches(',').count() == 1;
        if decimal_comma {
            field.replace(',', ".").parse().ok()
        } else {
            None
        }
    }
}

/// `v` as a converter prints it: rounded to 12 significant digits, then in the shortest form
/// that reads back as that value, so arithmetic noise (`1.0510000000000002`) does not reach a
/// table, while every digit a measurement can hold is kept. Zero is `0`, never `-0`.
pub fn shortest(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    if rounded == 0.0 {
        "0".to_string()
    } else {
        rounded.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sniffs_semicolons_and_decimal_commas() {
        let table = Table::read("t [ms]; F [N]\n0;1,5\n\n10;2,25\n;\n", "x.csv").unwrap();
        assert_eq!(table.rows.len(), 3);
        assert_eq!(table.rows[2].line, 4);
        assert_eq!(table.number(&table.rows[2], 1, "thrust").unwrap(), 2.25);
    }

    #[test]
    fn keeps_leading_comments_and_line_numbers() {
        let text = "# title \"quoted\n# a,b\n1,2\n# Event X\n3,4\n";
        let table = Table::read(text, "x.csv").unwrap();
        assert_eq!(table.leading_comments.len(), 2);
        assert_eq!(table.leading_comments[1].fields, ["a", "b"]);
        assert_eq!(table.rows[1].line, 5);
    }

    #[test]
    fn nan_and_empty_are_missing_but_words_are_errors() {
        let table = Table::read("1,NaN,,x,inf\n", "x.csv").unwrap();
        let row = &table.rows[0];
        assert_eq!(table.optional_number(row, 1, "Cd").unwrap(), None);
        assert_eq!(table.optional_number(row, 2, "Cd").unwrap(), None);
        assert!(table.optional_number(row, 3, "Cd").is_err());
        assert!(table.optional_number(row, 4, "Cd").is_err());
        assert!(table.number(row, 1, "Cd").is_err());
        assert_eq!(table.number(row, 9, "Cd").unwrap_err().line(), Some(1));
    }
}
