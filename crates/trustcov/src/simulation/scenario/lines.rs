//! Finding the line where a key is written, for error messages.
//!
//! A plain scan of the text that knows tables (`[robots]`), arrays of tables
//! (`[[robots.set]]`, numbered from 0 as `robots.set[0]`, `robots.set[1]`, ...)
//! and `key = value` lines; values spread over several lines are reported at
//! the line of their key.

/// The line (1-based) where `key` is assigned inside `table` (`""` for the
/// top level, `"robots"`, `"robots.set[2]"` for the third `[[robots.set]]`).
pub fn find_line(source: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for (k, raw) in source.lines().enumerate() {
        let line = raw.trim();
        if let Some(rest) = line.strip_prefix("[[") {
            if let Some(name) = rest.split("]]").next() {
                let name = name.trim().to_string();
                let index = match arrays.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => {
                        *count += 1;
                        *count - 1
                    }
                    None => {
                        arrays.push((name.clone(), 1));
                        0
                    }
                };
                current = format!("{name}[{index}]");
                if table == current && key.is_empty() {
                    return Some(k + 1);
                }
                continue;
            }
        } else if let Some(rest) = line.strip_prefix('[') {
            if let Some(name) = rest.split(']').next() {
                current = name.trim().to_string();
                if table == current && key.is_empty() {
                    return Some(k + 1);
                }
                continue;
            }
        }
        if current == table && !key.is_empty() {
            if let Some(rest) = line.strip_prefix(key) {
                if rest.trim_start().starts_with('=') {
                    return Some(k + 1);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::find_line;

    #[test]
    fn tables_arrays_of_tables_and_keys() {
        let text = "name = 'x'\n[robots]\nn = 3\nh = 1.0\n[[robots.set]]\nrobot = 0\n[[robots.set]]\nrobots = [1, 2]\nh = 0.5\n";
        assert_eq!(find_line(text, "", "name"), Some(1));
        assert_eq!(find_line(text, "robots", "h"), Some(4));
        assert_eq!(find_line(text, "robots", "n"), Some(3));
        assert_eq!(find_line(text, "robots.set[0]", "robot"), Some(6));
        assert_eq!(find_line(text, "robots.set[1]", "h"), Some(9));
        assert_eq!(find_line(text, "robots.set[1]", ""), Some(7));
        assert_eq!(find_line(text, "robots.set[1]", "robot"), None);
        assert_eq!(find_line(text, "robots", "w0"), None);
    }
}
