//! Reading numbers and strings out of JSON values, with a message that names what is missing.

use nalgebra::DMatrix;
use serde_json::Value;

/// The numbers of a JSON array.
pub(crate) fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("not a number: {x}")))
        .collect()
}

/// The string under `key`.
pub(crate) fn str_of<'a>(v: &'a Value, key: &str) -> &'a str {
    v[key]
        .as_str()
        .unwrap_or_else(|| panic!("key '{key}' is not a string"))
}

/// The array of numbers under `key`.
pub(crate) fn vec_of(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("key '{key}' is not an array"))
        .iter()
        .map(|x| {
            x.as_f64()
                .unwrap_or_else(|| panic!("key '{key}' holds a non-number"))
        })
        .collect()
}

/// The matrix under `key`, stored as a list of rows.
pub(crate) fn matrix_of(v: &Value, key: &str) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("key '{key}' is not an array of rows"))
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap_or_else(|| panic!("key '{key}': a row is not an array"))
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect();
    let ncols = rows[0].len();
    assert!(
        rows.iter().all(|r| r.len() == ncols),
        "key '{key}': ragged rows"
    );
    DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j])
}

/// The names of a block's `parameters` (objects with a `name`), in order.
pub(crate) fn parameter_names(block: &Value) -> Vec<String> {
    block["parameters"]
        .as_array()
        .unwrap_or_else(|| panic!("no parameters array: {block}"))
        .iter()
        .map(|p| str_of(p, "name").to_string())
        .collect()
}
