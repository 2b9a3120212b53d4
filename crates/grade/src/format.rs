//! Text a report writes for another program: HTML a browser shows as written, and CSV fields
//! a spreadsheet does not run.

/// A text field of `summary.csv` (a student's name or folder, which a student chooses): one
/// that starts as a spreadsheet formula would (`=`, `+`, `-`, `@`, a tab or a carriage
/// return) gets a `'` before it, so that a gradebook shows it as text (OWASP's advice against
/// CSV injection), and one holding a comma, a quote or a line break is quoted.
pub(crate) fn csv_field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@', '\t', '\r']) { format!("'{s}") } else { s.to_owned() };
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s }
}

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The reports' pages' style sheet.
pub(crate) const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:2em}table{border-collapse:collapse}\
    td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}.pass{background:#dfd}.fail{background:#fdd}\
    .error{background:#fec}img{width:256px;image-rendering:pixelated}figure{display:inline-block;margin:4px}";
