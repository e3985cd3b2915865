//! The paper's two experiments on the simulated scene: 3D gaze accuracy (`gaze`) and the
//! integrated system's task success (`tasks`), with their tables and SVG charts.

pub mod budget;
pub mod fit;
pub mod gaze;
pub mod svg;
pub mod tasks;

/// A table as CSV, written by the `csv` crate (fields with commas, quotes or line breaks are
/// quoted): a header row, then the rows.
pub fn csv_table<R: IntoIterator<Item = Vec<String>>>(header: &[&str], rows: R) -> String {
    let mut writer = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail, and every field is UTF-8.
    let _ = writer.write_record(header);
    for row in rows {
        let _ = writer.write_record(&row);
    }
    let bytes = writer.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_field_with_a_comma_or_a_quote_is_quoted() {
        let text = super::csv_table(
            &["name", "value"],
            [vec!["a, b".to_string(), "say \"hi\"".to_string()]],
        );
        assert_eq!(text, "name,value\n\"a, b\",\"say \"\"hi\"\"\"\n");
    }
}
