//! What a map must satisfy before any number of it is used: per-dataset checksums (bit rot,
//! an edited or damaged file) and the structural and numerical checks of
//! [`validate`] (finite values wherever `ok`/`done` say a point was solved, strictly
//! increasing axes, consistent shapes). Both run when a map is opened, never in the time
//! loop.

use super::map::{ContactMap, MapError, DDC_FIELDS, TDC_FIELDS};

/// Attribute holding a dataset's blake3 checksum (hex) of its row-major little-endian bytes.
pub const CHECKSUM_ATTR: &str = "blake3";

/// Root attribute naming the checksum scheme; maps written before checksums existed lack it
/// and are opened without the checksum test (the numerical checks still apply).
pub const CHECKSUM_SCHEME_ATTR: &str = "dataset_checksums";

/// Value of [`CHECKSUM_SCHEME_ATTR`].
pub const CHECKSUM_SCHEME: &str = "blake3 of each dataset's little-endian row-major bytes";

/// blake3 (hex) of the little-endian bytes of `v`.
pub fn checksum_f64(v: &[f64]) -> String {
    let mut h = blake3::Hasher::new();
    // in blocks: one update per element would cost more than the hash itself
    let mut buf = Vec::with_capacity(8 * v.len().min(8192));
    for block in v.chunks(8192) {
        buf.clear();
        for x in block {
            buf.extend_from_slice(&x.to_le_bytes());
        }
        h.update(&buf);
    }
    h.finalize().to_hex().to_string()
}

/// blake3 (hex) of `v`.
pub fn checksum_u8(v: &[u8]) -> String {
    blake3::hash(v).to_hex().to_string()
}

/// blake3 (hex) of the little-endian bytes of `v`.
pub fn checksum_i64(v: &[i64]) -> String {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    blake3::hash(&bytes).to_hex().to_string()
}

fn invalid(path: &str, dataset: &str, index: Option<usize>, problem: String) -> MapError {
    MapError::Invalid {
        path: path.to_string(),
        dataset: dataset.to_string(),
        index: index.map_or_else(String::new, |i| format!(" at index {i}")),
        problem,
    }
}

/// Refuse an axis that is empty, too short, not finite, not strictly increasing or not
/// positive where it must be.
fn axis(path: &str, name: &str, v: &[f64], min_len: usize, positive: bool) -> Result<(), MapError> {
    if v.len() < min_len {
        return Err(invalid(
            path,
            name,
            None,
            format!("has {} values, at least {min_len} needed", v.len()),
        ));
    }
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() || (positive && x <= 0.0) {
            let need = if positive {
                "positive and finite"
            } else {
                "finite"
            };
            return Err(invalid(
                path,
                name,
                Some(i),
                format!("value {x} is not {need}"),
            ));
        }
        if i > 0 && x <= v[i - 1] {
            return Err(invalid(
                path,
                name,
                Some(i),
                format!(
                    "value {x} does not exceed the previous one {} (axes strictly increase)",
                    v[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// Flags must be 0 or 1.
fn flags(path: &str, name: &str, v: &[u8]) -> Result<(), MapError> {
    match v.iter().position(|&f| f > 1) {
        Some(i) => Err(invalid(
            path,
            name,
            Some(i),
            format!("flag {} is neither 0 nor 1", v[i]),
        )),
        None => Ok(()),
    }
}

/// The checks a map passes before use, `path` naming it in the errors: axes (finite,
/// strictly increasing; loads and speeds positive; two load and two position nodes at
/// least), array lengths, 0/1 flags, failure indices inside the grid, every value finite
/// where the point is solved (`done`) and converged (`ok`), k_li finite and positive.
/// Errors name the dataset and its first bad flat index (row-major, as stored).
pub fn validate(map: &ContactMap, path: &str) -> Result<(), MapError> {
    let g = &map.grid;
    axis(path, "axes/speed_rpm", &g.speeds_rpm, 1, true)?;
    axis(path, "axes/load", &g.loads_n, 2, true)?;
    axis(path, "axes/position", &g.positions_m, 2, false)?;
    axis(path, "axes/crack", &g.cracks, 1, false)?;
    let n = g.contact_points();
    let np = g.positions_m.len();
    let nd = g.loads_n.len() * np;
    let len = |name: &str, found: usize, expected: usize| {
        if found == expected {
            Ok(())
        } else {
            Err(invalid(
                path,
                name,
                None,
                format!("has {found} values, the axes need {expected}"),
            ))
        }
    };
    len("done", map.done.len(), n)?;
    len("tdc/ok", map.tdc_ok.len(), n)?;
    len("ddc/ok", map.ddc_ok.len(), nd)?;
    len("structure/k_li", map.k_li.len(), g.cracks.len() * np)?;
    for ((name, _), v) in TDC_FIELDS.iter().zip(&map.tdc) {
        len(&format!("tdc/{name}"), v.len(), n)?;
    }
    for ((name, _), v) in DDC_FIELDS.iter().zip(&map.ddc) {
        len(&format!("ddc/{name}"), v.len(), nd)?;
    }
    flags(path, "done", &map.done)?;
    flags(path, "tdc/ok", &map.tdc_ok)?;
    flags(path, "ddc/ok", &map.ddc_ok)?;
    if let Some(&(i, _)) = map.failures.iter().find(|f| f.0 >= n) {
        return Err(invalid(
            path,
            "failures/index",
            None,
            format!("names point {i}, the grid has {n}"),
        ));
    }
    for ((name, _), v) in TDC_FIELDS.iter().zip(&map.tdc) {
        let bad = (0..n).find(|&i| map.done[i] == 1 && map.tdc_ok[i] == 1 && !v[i].is_finite());
        if let Some(i) = bad {
            let (a, b, c) = g.unflat(i);
            return Err(invalid(
                path,
                &format!("tdc/{name}"),
                Some(i),
                format!(
                    "(speed {a}, load {b}, position {c}) holds {} at a point marked solved \
                     (done = 1, ok = 1)",
                    v[i]
                ),
            ));
        }
    }
    // a dry point (load j, position k) is solved with the first speed's contact point
    for ((name, _), v) in DDC_FIELDS.iter().zip(&map.ddc) {
        let bad =
            (0..nd).find(|&di| map.done[di] == 1 && map.ddc_ok[di] == 1 && !v[di].is_finite());
        if let Some(di) = bad {
            return Err(invalid(
                path,
                &format!("ddc/{name}"),
                Some(di),
                format!(
                    "(load {}, position {}) holds {} at a point marked solved (done = 1, ok = 1)",
                    di / np,
                    di % np,
                    v[di]
                ),
            ));
        }
    }
    if let Some(i) = map.k_li.iter().position(|k| !(k.is_finite() && *k > 0.0)) {
        return Err(invalid(
            path,
            "structure/k_li",
            Some(i),
            format!(
                "(crack {}, position {}) holds {}, not a positive stiffness",
                i / np,
                i % np,
                map.k_li[i]
            ),
        ));
    }
    Ok(())
}
