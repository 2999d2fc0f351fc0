//! Dotted keys (`controller.eso.omega1`) over TOML tables: the one walker behind
//! `--set`, `--vary` and scenario loading, and the overlay of a user's table on the
//! defaults, which refuses unknown keys and wrong types naming the exact key.

use crate::error::ScenarioError;
use crate::named::did_you_mean;

/// The segments of a dotted key; refuses empty segments (`a..b`, `.a`, `a.`).
pub fn split(key: &str) -> Result<Vec<&str>, String> {
    let parts: Vec<&str> = key.trim().split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("empty key segment".into());
    }
    Ok(parts)
}

/// The value at a dotted key, if every segment exists; a number segment indexes an
/// array of tables (`faults.0.at`: the first `[[faults]]` event's `at`).
pub fn get<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = match v {
            toml::Value::Array(a) => a.get(p.parse::<usize>().ok()?)?,
            _ => v.as_table()?.get(p)?,
        };
    }
    Some(v)
}

/// Sets a dotted key, creating the tables on the way; refuses to descend into a value
/// that is not a table, naming the key prefix that is a value.
pub fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), ScenarioError> {
    let parts = split(key).map_err(|reason| ScenarioError::invalid(key, reason))?;
    let (last, path) = parts.split_last().expect("split never returns no segment");
    let mut t = table;
    let mut i = 0;
    while i < path.len() {
        let mut entry = t
            .entry(path[i].to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        // An array of tables is entered by the index that follows (`faults.0.at`).
        if entry.is_array() {
            let at = parts[..=i + 1].join(".");
            if i + 1 == path.len() {
                return Err(ScenarioError::invalid(at, "is an array element, not a key"));
            }
            let index = parts[i + 1].parse::<usize>().map_err(|_| {
                ScenarioError::invalid(&at, "is an array: expected an element index")
            })?;
            let a = entry.as_array_mut().expect("checked");
            let n = a.len();
            entry = a.get_mut(index).ok_or_else(|| {
                ScenarioError::invalid(&at, format!("no element {index}: the array has {n}"))
            })?;
            i += 1;
        }
        t = entry.as_table_mut().ok_or_else(|| {
            ScenarioError::invalid(parts[..=i].join("."), "is a value, not a table")
        })?;
        i += 1;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// A `--set`/`--vary` value: a TOML literal if it parses as one (`1.5`, `true`,
/// `[1, 2]`, `"x"`), else the bare text as a string (`fuzzy-smc`).
pub fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

/// `prefix.key` (or `key` at the top level).
pub fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Writes `user` over `defaults` (a complete table of every key with its default):
/// every key of `user` must exist in `defaults` with a value of the same TOML type
/// (an integer is accepted where a float is expected). Errors name the full dotted
/// key (`prefix.key`, `path.points[2][1]`), suggest the closest valid key for an
/// unknown one and list the valid keys.
pub fn overlay(
    defaults: &mut toml::Table,
    user: toml::Table,
    prefix: &str,
) -> Result<(), ScenarioError> {
    let mut everywhere = Vec::new();
    leaf_keys(defaults, prefix, &mut everywhere);
    overlay_at(defaults, user, prefix, &everywhere)
}

/// [`overlay`] below `prefix`; `everywhere` lists every dotted key of the whole
/// defaults table, for suggesting a key misplaced at another level (`k1` for
/// `controller.k1`).
fn overlay_at(
    defaults: &mut toml::Table,
    user: toml::Table,
    prefix: &str,
    everywhere: &[String],
) -> Result<(), ScenarioError> {
    for (key, value) in user {
        let full = join(prefix, &key);
        let Some(slot) = defaults.get_mut(&key) else {
            return Err(unknown_key(defaults, &key, &full, everywhere));
        };
        match (slot, value) {
            (toml::Value::Table(d), toml::Value::Table(u)) => overlay_at(d, u, &full, everywhere)?,
            (slot, value) => {
                conforms(slot, &value, &full)?;
                *slot = value;
            }
        }
    }
    Ok(())
}

/// Every dotted key below `prefix` (tables and values).
fn leaf_keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let full = join(prefix, k);
        if let toml::Value::Table(sub) = v {
            leaf_keys(sub, &full, out);
        }
        out.push(full);
    }
}

fn unknown_key(
    defaults: &toml::Table,
    key: &str,
    full: &str,
    everywhere: &[String],
) -> ScenarioError {
    let valid: Vec<&str> = defaults.keys().map(String::as_str).collect();
    let mut suggestion = did_you_mean(key, valid.iter().copied());
    if suggestion.is_empty() {
        let tail = format!(".{key}");
        if let Some(elsewhere) = everywhere.iter().find(|k| k.ends_with(&tail)) {
            suggestion = format!("; did you mean `{elsewhere}`?");
        }
    }
    ScenarioError::invalid(
        full,
        format!(
            "unknown key{suggestion}; expected one of: {}",
            valid.join(", ")
        ),
    )
}

/// The name of a TOML value's type, for messages.
fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "true or false",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// Checks that `value` has the shape of `template` (the default at `key`). Arrays are
/// checked element by element against the default's first element; when every
/// default element is an array of one length (a list of fixed-size tuples such as
/// `[x, z]` points), each element must have that length.
fn conforms(template: &toml::Value, value: &toml::Value, key: &str) -> Result<(), ScenarioError> {
    use toml::Value as V;
    let mismatch = || {
        ScenarioError::invalid(
            key,
            format!("expected {}, got {}", type_name(template), describe(value)),
        )
    };
    match (template, value) {
        (V::Float(_), V::Float(_) | V::Integer(_))
        | (V::Integer(_), V::Integer(_))
        | (V::String(_), V::String(_))
        | (V::Boolean(_), V::Boolean(_))
        | (V::Datetime(_), V::Datetime(_)) => Ok(()),
        (V::Table(t), V::Table(u)) => overlay(&mut t.clone(), u.clone(), key),
        (V::Array(t), V::Array(u)) => {
            let Some(first) = t.first() else {
                return Ok(());
            };
            let tuple_len = match first {
                V::Array(a)
                    if t.iter()
                        .all(|e| e.as_array().map(Vec::len) == Some(a.len())) =>
                {
                    Some(a.len())
                }
                _ => None,
            };
            for (i, element) in u.iter().enumerate() {
                let at = format!("{key}[{i}]");
                conforms(first, element, &at)?;
                if let (Some(n), Some(e)) = (tuple_len, element.as_array()) {
                    if e.len() != n {
                        return Err(ScenarioError::invalid(
                            at,
                            format!("expected {n} numbers, got {}", e.len()),
                        ));
                    }
                }
            }
            Ok(())
        }
        _ => Err(mismatch()),
    }
}

/// A value's type and, for scalars, the value itself.
fn describe(v: &toml::Value) -> String {
    match v {
        toml::Value::Table(_) | toml::Value::Array(_) => type_name(v).to_string(),
        toml::Value::String(text) => {
            out_of_range(text).unwrap_or_else(|| format!("{} ({v})", type_name(v)))
        }
        scalar => format!("{} ({scalar})", type_name(v)),
    }
}

/// A `--set` text that is a number TOML cannot hold (so [`parse_value`] kept it as a
/// string): an integer beyond i64 or a float beyond f64, said as such (issue 20, item 8).
fn out_of_range(text: &str) -> Option<String> {
    let t = text.trim();
    let digits = t.strip_prefix(['-', '+']).unwrap_or(t);
    if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
        return Some(format!(
            "an integer beyond TOML's range ({t}; TOML integers lie within ±{})",
            i64::MAX
        ));
    }
    let spelled_infinite = digits.to_ascii_lowercase().starts_with("inf");
    match t.parse::<f64>() {
        Ok(x) if x.is_infinite() && !spelled_infinite => Some(format!(
            "a number beyond the range of a double ({t}; the largest is {:e})",
            f64::MAX
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn a_number_segment_indexes_an_array_of_tables() {
        let mut t = table("[[faults]]\nkind = \"fin_jam\"\nat = 1.0\n");
        set(&mut t, "faults.0.at", toml::Value::Float(2.0)).unwrap();
        assert_eq!(get(&t, "faults.0.at"), Some(&toml::Value::Float(2.0)));
        assert_eq!(get(&t, "faults.1.at"), None);
        let err = |k: &str| match set(&mut t.clone(), k, toml::Value::Float(2.0)) {
            Err(ScenarioError::Invalid { key, reason }) => format!("{key}: {reason}"),
            other => panic!("{other:?}"),
        };
        assert_eq!(
            err("faults.1.at"),
            "faults.1: no element 1: the array has 1"
        );
        assert_eq!(
            err("faults.x.at"),
            "faults.x: is an array: expected an element index"
        );
        assert_eq!(err("faults.0"), "faults.0: is an array element, not a key");
    }

    #[test]
    fn get_and_set_walk_dotted_keys() {
        let mut t = table("a = 1\n[b]\nc = 2.0\n");
        assert_eq!(get(&t, "b.c"), Some(&toml::Value::Float(2.0)));
        assert_eq!(get(&t, "b.x"), None);
        set(&mut t, "b.d.e", toml::Value::Integer(3)).unwrap();
        assert_eq!(get(&t, "b.d.e"), Some(&toml::Value::Integer(3)));
        let e = set(&mut t, "a.z", toml::Value::Integer(0)).unwrap_err();
        assert_eq!(e.to_string(), "`a`: is a value, not a table");
        assert!(set(&mut t, "b..c", toml::Value::Integer(0)).is_err());
    }

    #[test]
    fn values_are_toml_literals_or_bare_strings() {
        assert_eq!(parse_value("1.5"), toml::Value::Float(1.5));
        assert_eq!(
            parse_value("fuzzy-smc"),
            toml::Value::String("fuzzy-smc".into())
        );
        assert_eq!(parse_value("\"x y\""), toml::Value::String("x y".into()));
        assert_eq!(parse_value("[1, 2]").as_array().map(Vec::len), Some(2));
    }

    #[test]
    fn overlay_refuses_unknown_keys_and_wrong_types_by_exact_key() {
        let defaults = table(
            "duration = 1.0\nsteps = 3\n[controller]\nk1 = 5.0\n[path]\npoints = [[0.0, 1.0], [2.0, 3.0]]\n",
        );
        let run = |user: &str| {
            let mut d = defaults.clone();
            overlay(&mut d, table(user), "").map(|_| d)
        };
        let merged = run("duration = 2\n[controller]\nk1 = 1.0\n").unwrap();
        assert_eq!(
            get(&merged, "controller.k1"),
            Some(&toml::Value::Float(1.0))
        );
        assert_eq!(get(&merged, "steps"), Some(&toml::Value::Integer(3)));
        let e = run("[controller]\nk2 = 1.0\n").unwrap_err().to_string();
        assert!(
            e.starts_with("`controller.k2`: unknown key; did you mean `k1`?"),
            "{e}"
        );
        let e = run("k1 = 1.0\n").unwrap_err().to_string();
        assert!(
            e.starts_with("`k1`: unknown key; did you mean `controller.k1`?"),
            "{e}"
        );
        let e = run("[controler]\nk1 = 1.0\n").unwrap_err().to_string();
        assert!(
            e.contains("`controler`") && e.contains("did you mean `controller`"),
            "{e}"
        );
        let e = run("steps = 1.5\n").unwrap_err().to_string();
        assert_eq!(e, "`steps`: expected an integer, got a number (1.5)");
        let e = run("duration = \"long\"\n").unwrap_err().to_string();
        assert_eq!(e, "`duration`: expected a number, got a string (\"long\")");
        // A --set number TOML cannot hold arrives as a string: say what it is.
        let e = run("[controller]\nk1 = \"1e309\"\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "`controller.k1`: expected a number, got a number beyond the range of a double \
             (1e309; the largest is 1.7976931348623157e308)"
        );
        let e = run("steps = \"18446744073709551615\"\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "`steps`: expected an integer, got an integer beyond TOML's range \
             (18446744073709551615; TOML integers lie within ±9223372036854775807)"
        );
        let e = run("duration = \"inf\"\n").unwrap_err().to_string();
        assert_eq!(e, "`duration`: expected a number, got a string (\"inf\")");
        assert_eq!(parse_value("1e309"), toml::Value::String("1e309".into()));
        let e = run("[path]\npoints = [[0.0, 1.0], [2.0, \"x\"]]\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("`path.points[1][1]`: expected a number"),
            "{e}"
        );
        let e = run("[path]\npoints = [[0.0, 1.0, 2.0]]\n")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "`path.points[0]`: expected 2 numbers, got 3");
        let e = run("controller = 3\n").unwrap_err().to_string();
        assert!(e.starts_with("`controller`: expected a table"), "{e}");
    }
}
