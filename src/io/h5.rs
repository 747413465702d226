//! HDF5 files behind one small interface (binding: `hdf5-pure` ~0.47).
//!
//! Every HDF5 access of the project goes through this module, so the binding can be swapped
//! by rewriting this file alone. Nothing of `hdf5_pure` appears in the public API.
//!
//! * [`H5Writer`] collects datasets, groups and attributes in memory and serialises them in
//!   one go with [`H5Writer::write_atomic`] (temporary file in the same directory, fsync,
//!   rename: a reader never sees a half-written file, and a failed write leaves an existing
//!   file untouched).
//! * [`H5Reader`] reads a whole file into memory (maps are small) and hands out whole
//!   datasets with their shapes, and attributes.
//!
//! Conventions:
//! * Paths are `/`-separated (`"grid/s_m"`); a leading `/` is accepted and ignored; `""` or
//!   `"/"` is the root group. Writing a dataset at `"a/b/c"` creates the groups `a` and `a/b`.
//! * Data are stored row-major (C order, as h5py/numpy expect), little-endian.
//! * String attributes are variable-length UTF-8 strings, which h5py returns as `str`.
//! * Every `dataset_*` write takes a `units` string, stored as the dataset's `"units"`
//!   attribute (use `"1"` for dimensionless quantities, `""` for flags/counters if nothing
//!   better applies).
//! * Named dimensions ([`H5Writer::coordinate`], [`H5Writer::dims`]) follow the netCDF-4
//!   attribute conventions that h5netcdf (and so `xarray.open_dataset(.., engine="h5netcdf")`)
//!   reads without object references, which the binding cannot write into attributes
//!   (`DIMENSION_LIST` is a variable-length sequence of references): a coordinate is a
//!   dimension scale (`CLASS`, `NAME`, `_Netcdf4Dimid`), a data variable names its
//!   dimensions by their ids (`_Netcdf4Coordinates`, read by h5netcdf only on datasets that
//!   are themselves marked `CLASS = "DIMENSION_SCALE"`, so data variables carry that mark
//!   and an id of their own too). See docs/schema.md.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Name of the attribute that carries a dataset's units.
pub const UNITS_ATTR: &str = "units";

/// netCDF-4 / HDF5 dimension-scale attributes ([`H5Writer::coordinate`], [`H5Writer::dims`]).
const CLASS_ATTR: &str = "CLASS";
const DIMENSION_SCALE: &str = "DIMENSION_SCALE";
const NAME_ATTR: &str = "NAME";
const DIMID_ATTR: &str = "_Netcdf4Dimid";
const COORDINATES_ATTR: &str = "_Netcdf4Coordinates";

/// Errors of the HDF5 layer. Every variant names the file or object concerned.
#[derive(Debug, thiserror::Error)]
pub enum H5Error {
    /// The file could not be read or written.
    #[error("HDF5 I/O error on {path}: {message}", path = .path.display())]
    Io {
        /// File concerned.
        path: PathBuf,
        /// What the operating system said.
        message: String,
    },
    /// The bytes are not a valid (complete) HDF5 file, or the binding could not decode them.
    #[error("{path} is not a valid HDF5 file: {message}", path = .path.display())]
    Format {
        /// File concerned (`<memory>` before a file is named).
        path: PathBuf,
        /// Details.
        message: String,
    },
    /// A dataset, group or attribute does not exist.
    #[error("{path}: no object or attribute named '{name}'", path = .path.display())]
    Missing {
        /// File concerned.
        path: PathBuf,
        /// Object path, or `object@attribute` for an attribute.
        name: String,
    },
    /// The stored element type is not the one asked for.
    #[error("'{name}' holds {found}, expected {expected}")]
    Type {
        /// Object path or `object@attribute`.
        name: String,
        /// Type asked for.
        expected: String,
        /// Type stored.
        found: String,
    },
    /// Data length and shape disagree (writing), or the stored shape is unusable (reading).
    #[error("'{name}': shape mismatch: expected {expected}, found {found}")]
    Shape {
        /// Object path.
        name: String,
        /// What was expected.
        expected: String,
        /// What was found.
        found: String,
    },
    /// An invalid object path, or a name used both as a group and as a dataset.
    #[error("invalid HDF5 path '{name}': {message}")]
    Path {
        /// The path as given.
        name: String,
        /// What is wrong with it.
        message: String,
    },
}

// --------------------------------------------------------------------------------------------
// Paths
// --------------------------------------------------------------------------------------------

/// Split an object path into its components (root = empty list).
fn components(path: &str) -> Result<Vec<&str>, H5Error> {
    let trimmed = path.strip_prefix('/').unwrap_or(path);
    if trimmed.is_empty() {
        return Ok(Vec::new());
    }
    let parts: Vec<&str> = trimmed.split('/').collect();
    for p in &parts {
        if p.is_empty() || *p == "." || *p == ".." {
            return Err(H5Error::Path {
                name: path.to_string(),
                message: "empty, '.' or '..' component".into(),
            });
        }
    }
    Ok(parts)
}

fn normalise(path: &str) -> String {
    path.trim_start_matches('/').to_string()
}

// --------------------------------------------------------------------------------------------
// Writer
// --------------------------------------------------------------------------------------------

#[derive(Debug, Clone, PartialEq)]
enum Attr {
    Str(String),
    /// Fixed-length ASCII (h5py: `bytes`), what the dimension-scale conventions compare.
    Ascii(String),
    F64(f64),
    I64(i64),
    I32(i32),
    I32Array(Vec<i32>),
    F64Array(Vec<f64>),
}

#[derive(Debug, Clone)]
enum Data {
    F64(Vec<f64>),
    U8(Vec<u8>),
    I64(Vec<i64>),
}

#[derive(Debug, Clone)]
struct DatasetNode {
    data: Data,
    shape: Vec<usize>,
    attrs: BTreeMap<String, Attr>,
}

#[derive(Debug, Clone, Default)]
struct GroupNode {
    groups: BTreeMap<String, GroupNode>,
    datasets: BTreeMap<String, DatasetNode>,
    attrs: BTreeMap<String, Attr>,
}

impl GroupNode {
    /// The group at `parts`, created (with its parents) if `create`.
    fn group_mut(
        &mut self,
        parts: &[&str],
        full: &str,
        create: bool,
    ) -> Result<&mut GroupNode, H5Error> {
        let mut node = self;
        for (i, p) in parts.iter().enumerate() {
            if node.datasets.contains_key(*p) {
                return Err(H5Error::Path {
                    name: full.to_string(),
                    message: format!("'{}' is a dataset, not a group", parts[..=i].join("/")),
                });
            }
            if !create && !node.groups.contains_key(*p) {
                return Err(H5Error::Path {
                    name: full.to_string(),
                    message: format!(
                        "no group or dataset '{}' written yet",
                        parts[..=i].join("/")
                    ),
                });
            }
            node = node.groups.entry((*p).to_string()).or_default();
        }
        Ok(node)
    }

    /// The attribute table of the object at `path` (group or dataset), which must exist.
    fn attrs_mut(&mut self, path: &str) -> Result<&mut BTreeMap<String, Attr>, H5Error> {
        let parts = components(path)?;
        let Some((last, parents)) = parts.split_last() else {
            return Ok(&mut self.attrs);
        };
        let parent = self.group_mut(parents, path, false)?;
        if let Some(ds) = parent.datasets.get_mut(*last) {
            return Ok(&mut ds.attrs);
        }
        match parent.groups.get_mut(*last) {
            Some(g) => Ok(&mut g.attrs),
            None => Err(H5Error::Path {
                name: path.to_string(),
                message: "no group or dataset of that name written yet".into(),
            }),
        }
    }
}

/// Builds an HDF5 file in memory; [`H5Writer::write_atomic`] puts it on disk.
#[derive(Debug, Clone, Default)]
pub struct H5Writer {
    root: GroupNode,
    /// Next netCDF-4 dimension id: unique within the file, coordinates and data variables.
    next_dimid: i32,
}

impl H5Writer {
    /// An empty file (root group only).
    pub fn new() -> Self {
        Self::default()
    }

    /// Create (or extend) the group at `path`, with its parents. Groups are also created
    /// implicitly by dataset paths; this is for groups that only carry attributes.
    pub fn group(&mut self, path: &str) -> Result<(), H5Error> {
        let parts = components(path)?;
        self.root.group_mut(&parts, path, true).map(|_| ())
    }

    fn put(
        &mut self,
        path: &str,
        data: Data,
        len: usize,
        shape: &[usize],
        units: &str,
    ) -> Result<(), H5Error> {
        let parts = components(path)?;
        let Some((last, parents)) = parts.split_last() else {
            return Err(H5Error::Path {
                name: path.to_string(),
                message: "a dataset needs a name (the root is a group)".into(),
            });
        };
        if shape.is_empty() {
            return Err(H5Error::Shape {
                name: path.to_string(),
                expected: "at least one dimension (store a scalar as shape [1] or an attribute)"
                    .into(),
                found: "[]".into(),
            });
        }
        let n: usize = shape.iter().product();
        if n != len {
            return Err(H5Error::Shape {
                name: path.to_string(),
                expected: format!("{n} elements for shape {shape:?}"),
                found: format!("{len} elements"),
            });
        }
        let parent = self.root.group_mut(parents, path, true)?;
        if parent.groups.contains_key(*last) {
            return Err(H5Error::Path {
                name: path.to_string(),
                message: "already a group".into(),
            });
        }
        let mut attrs = BTreeMap::new();
        attrs.insert(UNITS_ATTR.to_string(), Attr::Str(units.to_string()));
        // A second write of the same path replaces the first.
        parent.datasets.insert(
            (*last).to_string(),
            DatasetNode {
                data,
                shape: shape.to_vec(),
                attrs,
            },
        );
        Ok(())
    }

    /// Store a row-major `f64` array of the given `shape` at `path`, with a `"units"`
    /// attribute.
    pub fn dataset_f64(
        &mut self,
        path: &str,
        data: &[f64],
        shape: &[usize],
        units: &str,
    ) -> Result<(), H5Error> {
        self.put(path, Data::F64(data.to_vec()), data.len(), shape, units)
    }

    /// Store a row-major `u8` array (status flags) at `path`, with a `"units"` attribute.
    pub fn dataset_u8(
        &mut self,
        path: &str,
        data: &[u8],
        shape: &[usize],
        units: &str,
    ) -> Result<(), H5Error> {
        self.put(path, Data::U8(data.to_vec()), data.len(), shape, units)
    }

    /// Store a row-major `i64` array (counters) at `path`, with a `"units"` attribute.
    pub fn dataset_i64(
        &mut self,
        path: &str,
        data: &[i64],
        shape: &[usize],
        units: &str,
    ) -> Result<(), H5Error> {
        self.put(path, Data::I64(data.to_vec()), data.len(), shape, units)
    }

    fn set_attr(&mut self, obj: &str, name: &str, value: Attr) -> Result<(), H5Error> {
        if name.is_empty() {
            return Err(H5Error::Path {
                name: format!("{obj}@"),
                message: "empty attribute name".into(),
            });
        }
        self.root.attrs_mut(obj)?.insert(name.to_string(), value);
        Ok(())
    }

    /// Variable-length UTF-8 string attribute `name` on the group or dataset `obj` (`""` =
    /// root), which must already have been written. Replaces an attribute of the same name.
    pub fn attr_str(&mut self, obj: &str, name: &str, value: &str) -> Result<(), H5Error> {
        self.set_attr(obj, name, Attr::Str(value.to_string()))
    }

    /// Scalar `f64` attribute (see [`H5Writer::attr_str`]).
    pub fn attr_f64(&mut self, obj: &str, name: &str, value: f64) -> Result<(), H5Error> {
        self.set_attr(obj, name, Attr::F64(value))
    }

    /// Scalar `i64` attribute (see [`H5Writer::attr_str`]).
    pub fn attr_i64(&mut self, obj: &str, name: &str, value: i64) -> Result<(), H5Error> {
        self.set_attr(obj, name, Attr::I64(value))
    }

    /// 1-D `f64` array attribute (see [`H5Writer::attr_str`]).
    pub fn attr_f64_array(&mut self, obj: &str, name: &str, value: &[f64]) -> Result<(), H5Error> {
        self.set_attr(obj, name, Attr::F64Array(value.to_vec()))
    }

    /// The dataset written at `path`.
    fn dataset_node(&mut self, path: &str) -> Result<&mut DatasetNode, H5Error> {
        let parts = components(path)?;
        let missing = || H5Error::Path {
            name: path.to_string(),
            message: "no dataset of that name written yet".into(),
        };
        let (last, parents) = parts.split_last().ok_or_else(missing)?;
        let parent = self.root.group_mut(parents, path, false)?;
        parent.datasets.get_mut(*last).ok_or_else(missing)
    }

    fn take_dimid(&mut self) -> i32 {
        self.next_dimid += 1;
        self.next_dimid - 1
    }

    /// Make the 1-D dataset at `path` the coordinate variable of the dimension named like
    /// it (its last path component): the values label that axis for every dataset of its
    /// group and the groups below that names it in [`H5Writer::dims`]. `long_name` is the
    /// CF attribute of that name.
    pub fn coordinate(&mut self, path: &str, long_name: &str) -> Result<(), H5Error> {
        let id = self.take_dimid();
        let name = components(path)?
            .last()
            .copied()
            .unwrap_or_default()
            .to_string();
        let ds = self.dataset_node(path)?;
        if ds.shape.len() != 1 {
            return Err(H5Error::Shape {
                name: path.to_string(),
                expected: "one dimension (a coordinate)".into(),
                found: format!("{:?}", ds.shape),
            });
        }
        ds.attrs
            .insert(CLASS_ATTR.into(), Attr::Ascii(DIMENSION_SCALE.into()));
        ds.attrs.insert(NAME_ATTR.into(), Attr::Ascii(name));
        ds.attrs.insert(DIMID_ATTR.into(), Attr::I32(id));
        ds.attrs
            .insert("long_name".into(), Attr::Str(long_name.to_string()));
        Ok(())
    }

    /// Name the dimensions of the dataset at `path`, one coordinate (a path given to
    /// [`H5Writer::coordinate`]) per axis, in the dataset's group or a group above it and as
    /// long as the axis; `long_name` is the CF attribute of that name.
    pub fn dims(&mut self, path: &str, coords: &[&str], long_name: &str) -> Result<(), H5Error> {
        let parts = components(path)?;
        let group = &parts[..parts.len().saturating_sub(1)];
        let shape = self.dataset_node(path)?.shape.clone();
        if coords.len() != shape.len() {
            return Err(H5Error::Shape {
                name: path.to_string(),
                expected: format!("{} dimension names", shape.len()),
                found: format!("{} ({coords:?})", coords.len()),
            });
        }
        let mut ids = Vec::with_capacity(coords.len());
        for (axis, c) in coords.iter().enumerate() {
            let cparts = components(c)?;
            let above = group.starts_with(&cparts[..cparts.len().saturating_sub(1)]);
            let node = self.dataset_node(c)?;
            let id = match node.attrs.get(DIMID_ATTR) {
                Some(Attr::I32(id)) if above && node.attrs.contains_key(NAME_ATTR) => *id,
                _ => {
                    return Err(H5Error::Path {
                        name: path.to_string(),
                        message: format!(
                            "'{c}' is not a coordinate in the group of the dataset or above it"
                        ),
                    })
                }
            };
            if node.shape != [shape[axis]] {
                return Err(H5Error::Shape {
                    name: path.to_string(),
                    expected: format!(
                        "axis {axis} as long as its coordinate '{c}' {:?}",
                        node.shape
                    ),
                    found: format!("{shape:?}"),
                });
            }
            ids.push(id);
        }
        // a data variable is marked as a dimension of its group (see the module doc), so one
        // named like a coordinate of a group above would hide that dimension there
        let name = parts.last().copied().unwrap_or_default();
        for depth in 0..group.len() {
            let above = self.root.group_mut(&group[..depth], path, false)?;
            if above
                .datasets
                .get(name)
                .is_some_and(|d| d.attrs.contains_key(NAME_ATTR))
            {
                return Err(H5Error::Path {
                    name: path.to_string(),
                    message: format!(
                        "named like the coordinate '{}' above it, whose dimension it would hide",
                        [&group[..depth], &[name]].concat().join("/")
                    ),
                });
            }
        }
        let own = self.take_dimid();
        let ds = self.dataset_node(path)?;
        ds.attrs
            .insert(CLASS_ATTR.into(), Attr::Ascii(DIMENSION_SCALE.into()));
        ds.attrs.insert(DIMID_ATTR.into(), Attr::I32(own));
        ds.attrs
            .insert(COORDINATES_ATTR.into(), Attr::I32Array(ids));
        ds.attrs
            .insert("long_name".into(), Attr::Str(long_name.to_string()));
        Ok(())
    }

    /// Serialise to the bytes of an HDF5 file.
    pub fn to_bytes(&self) -> Result<Vec<u8>, H5Error> {
        let mut fb = hdf5_pure::FileBuilder::new();
        for (name, ds) in &self.root.datasets {
            fill_dataset(fb.create_dataset(name), ds);
        }
        for (name, g) in &self.root.groups {
            let finished = build_group(fb.create_group(name), g);
            fb.add_group(finished);
        }
        for (name, a) in &self.root.attrs {
            fb.set_attr(name, attr_value(a));
        }
        fb.finish().map_err(|e| H5Error::Format {
            path: PathBuf::from("<memory>"),
            message: format!("serialising: {e}"),
        })
    }

    /// Serialise and write to `path` atomically: a temporary file in the same directory,
    /// fsync, rename. On failure an existing file at `path` is left as it was and no
    /// temporary file remains. Parent directories are created.
    pub fn write_atomic(&self, path: &Path) -> Result<(), H5Error> {
        let bytes = self.to_bytes().map_err(|e| match e {
            H5Error::Format { message, .. } => H5Error::Format {
                path: path.to_path_buf(),
                message,
            },
            other => other,
        })?;
        crate::io::write_atomic(path, &bytes).map_err(|e| H5Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }
}

fn attr_value(a: &Attr) -> hdf5_pure::AttrValue {
    use hdf5_pure::AttrValue;
    match a {
        Attr::Str(s) => AttrValue::VarLenString(s.clone()),
        Attr::Ascii(s) => AttrValue::AsciiString(s.clone()),
        Attr::F64(v) => AttrValue::F64(*v),
        Attr::I64(v) => AttrValue::I64(*v),
        Attr::I32(v) => AttrValue::I32(*v),
        Attr::I32Array(v) => AttrValue::I32Array(v.clone()),
        Attr::F64Array(v) => AttrValue::F64Array(v.clone()),
    }
}

fn fill_dataset(db: &mut hdf5_pure::DatasetBuilder, ds: &DatasetNode) {
    match &ds.data {
        Data::F64(v) => db.with_f64_data(v),
        Data::U8(v) => db.with_u8_data(v),
        Data::I64(v) => db.with_i64_data(v),
    };
    let shape: Vec<u64> = ds.shape.iter().map(|&d| d as u64).collect();
    db.with_shape(&shape);
    for (name, a) in &ds.attrs {
        db.set_attr(name, attr_value(a));
    }
}

fn build_group(mut gb: hdf5_pure::GroupBuilder, node: &GroupNode) -> hdf5_pure::FinishedGroup {
    for (name, ds) in &node.datasets {
        fill_dataset(gb.create_dataset(name), ds);
    }
    for (name, child) in &node.groups {
        let finished = build_group(gb.create_group(name), child);
        gb.add_group(finished);
    }
    for (name, a) in &node.attrs {
        gb.set_attr(name, attr_value(a));
    }
    gb.finish()
}

// --------------------------------------------------------------------------------------------
// Reader
// --------------------------------------------------------------------------------------------

fn walk(
    group: &hdf5_pure::Group,
    prefix: &str,
    datasets: &mut Vec<String>,
    groups: &mut Vec<String>,
) -> Result<(), hdf5_pure::Error> {
    let join = |n: &str| {
        if prefix.is_empty() {
            n.to_string()
        } else {
            format!("{prefix}/{n}")
        }
    };
    let mut ds = group.datasets()?;
    ds.sort();
    datasets.extend(ds.iter().map(|n| join(n)));
    let mut gs = group.groups()?;
    gs.sort();
    for g in gs {
        let full = join(&g);
        let child = group.group(&g)?;
        groups.push(full.clone());
        walk(&child, &full, datasets, groups)?;
    }
    Ok(())
}

/// An HDF5 file read whole into memory.
pub struct H5Reader {
    path: PathBuf,
    file: hdf5_pure::File,
    /// Dataset and group paths, sorted, collected at open.
    datasets: Vec<String>,
    groups: Vec<String>,
}

impl std::fmt::Debug for H5Reader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("H5Reader")
            .field("path", &self.path)
            .finish()
    }
}

impl H5Reader {
    /// Open and check `path`. A missing file gives [`H5Error::Io`]; a file that is not HDF5,
    /// or is shorter than its superblock says (truncated), gives [`H5Error::Format`]; both
    /// name the path. Every object of the file is visited once, so a file that opens is
    /// readable throughout.
    pub fn open(path: &Path) -> Result<Self, H5Error> {
        let bytes = std::fs::read(path).map_err(|e| H5Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_bytes(bytes, path)
    }

    /// Parse an HDF5 image held in memory; `path` is only used in error messages.
    pub fn from_bytes(bytes: Vec<u8>, path: &Path) -> Result<Self, H5Error> {
        let fmt_err = |message: String| H5Error::Format {
            path: path.to_path_buf(),
            message,
        };
        let len = bytes.len() as u64;
        if len < 8 || &bytes[..8] != b"\x89HDF\r\n\x1a\n" {
            return Err(fmt_err(format!(
                "no HDF5 signature at offset 0 ({len} bytes)"
            )));
        }
        let file = hdf5_pure::File::from_bytes(bytes).map_err(|e| fmt_err(e.to_string()))?;
        let eof = file.superblock().eof_address;
        if eof > len {
            return Err(fmt_err(format!(
                "truncated: the superblock says the file ends at byte {eof}, it has {len} bytes"
            )));
        }
        // Walk the whole hierarchy once so structural damage is reported at open.
        let (mut names, mut groups) = (Vec::new(), Vec::new());
        walk(&file.root(), "", &mut names, &mut groups)
            .map_err(|e| fmt_err(format!("reading the group structure: {e}")))?;
        names.sort();
        groups.sort();
        let reader = H5Reader {
            path: path.to_path_buf(),
            file,
            datasets: names,
            groups,
        };
        for n in &reader.datasets {
            let ds = reader
                .file
                .dataset(n)
                .map_err(|e| fmt_err(format!("dataset '{n}': {e}")))?;
            ds.shape()
                .and_then(|_| ds.dtype())
                .and_then(|_| ds.attrs())
                .map_err(|e| fmt_err(format!("dataset '{n}': {e}")))?;
        }
        Ok(reader)
    }

    /// The file this reader was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every dataset path in the file (recursive, sorted, no leading `/`).
    pub fn dataset_names(&self) -> Vec<String> {
        self.datasets.clone()
    }

    /// Every group path in the file except the root (recursive, sorted, no leading `/`).
    pub fn group_names(&self) -> Vec<String> {
        self.groups.clone()
    }

    /// Whether a dataset or group exists at `path` (`""` is the root and always exists).
    pub fn has(&self, path: &str) -> bool {
        let p = normalise(path);
        p.is_empty() || self.is_dataset(&p) || self.groups.binary_search(&p).is_ok()
    }

    fn is_dataset(&self, p: &str) -> bool {
        self.datasets
            .binary_search_by(|n| n.as_str().cmp(p))
            .is_ok()
    }

    fn missing(&self, name: &str) -> H5Error {
        H5Error::Missing {
            path: self.path.clone(),
            name: name.to_string(),
        }
    }

    fn format(&self, name: &str, e: hdf5_pure::Error) -> H5Error {
        H5Error::Format {
            path: self.path.clone(),
            message: format!("'{name}': {e}"),
        }
    }

    fn dataset(&self, path: &str) -> Result<hdf5_pure::Dataset, H5Error> {
        let p = normalise(path);
        if !self.is_dataset(&p) {
            return Err(self.missing(&p));
        }
        self.file.dataset(&p).map_err(|e| self.format(&p, e))
    }

    /// Shape of the dataset at `path`, without reading its data.
    pub fn shape(&self, path: &str) -> Result<Vec<usize>, H5Error> {
        let ds = self.dataset(path)?;
        let shape = ds.shape().map_err(|e| self.format(path, e))?;
        Ok(shape.iter().map(|&d| d as usize).collect())
    }

    fn read<T>(
        &self,
        path: &str,
        expected: hdf5_pure::DType,
        read: impl Fn(&hdf5_pure::Dataset) -> Result<Vec<T>, hdf5_pure::Error>,
    ) -> Result<(Vec<T>, Vec<usize>), H5Error> {
        let p = normalise(path);
        let ds = self.dataset(&p)?;
        let dtype = ds.dtype().map_err(|e| self.format(&p, e))?;
        if dtype != expected {
            return Err(H5Error::Type {
                name: p,
                expected: expected.to_string(),
                found: dtype.to_string(),
            });
        }
        let shape: Vec<usize> = ds
            .shape()
            .map_err(|e| self.format(&p, e))?
            .iter()
            .map(|&d| d as usize)
            .collect();
        let data = read(&ds).map_err(|e| self.format(&p, e))?;
        let n: usize = shape.iter().product();
        if data.len() != n {
            return Err(H5Error::Shape {
                name: p,
                expected: format!("{n} elements for shape {shape:?}"),
                found: format!("{} elements", data.len()),
            });
        }
        Ok((data, shape))
    }

    /// The `f64` dataset at `path`: row-major data and shape. A dataset of another element
    /// type gives [`H5Error::Type`] (no silent conversion).
    pub fn dataset_f64(&self, path: &str) -> Result<(Vec<f64>, Vec<usize>), H5Error> {
        self.read(path, hdf5_pure::DType::F64, |d| d.read_f64())
    }

    /// The `u8` dataset at `path` (see [`H5Reader::dataset_f64`]).
    pub fn dataset_u8(&self, path: &str) -> Result<(Vec<u8>, Vec<usize>), H5Error> {
        self.read(path, hdf5_pure::DType::U8, |d| d.read_u8())
    }

    /// The `i64` dataset at `path` (see [`H5Reader::dataset_f64`]).
    pub fn dataset_i64(&self, path: &str) -> Result<(Vec<i64>, Vec<usize>), H5Error> {
        self.read(path, hdf5_pure::DType::I64, |d| d.read_i64())
    }

    fn attrs_of(
        &self,
        obj: &str,
    ) -> Result<std::collections::HashMap<String, hdf5_pure::AttrValue>, H5Error> {
        let p = normalise(obj);
        if p.is_empty() {
            return self.file.root().attrs().map_err(|e| self.format("/", e));
        }
        if self.is_dataset(&p) {
            let ds = self.file.dataset(&p).map_err(|e| self.format(&p, e))?;
            return ds.attrs().map_err(|e| self.format(&p, e));
        }
        if self.groups.binary_search(&p).is_err() {
            return Err(self.missing(&p));
        }
        let g = self.file.group(&p).map_err(|e| self.format(&p, e))?;
        g.attrs().map_err(|e| self.format(&p, e))
    }

    fn attr(&self, obj: &str, name: &str) -> Result<hdf5_pure::AttrValue, H5Error> {
        let mut attrs = self.attrs_of(obj)?;
        attrs
            .remove(name)
            .ok_or_else(|| self.missing(&format!("{}@{name}", normalise(obj))))
    }

    fn type_err(obj: &str, name: &str, expected: &str, v: &hdf5_pure::AttrValue) -> H5Error {
        H5Error::Type {
            name: format!("{}@{name}", normalise(obj)),
            expected: expected.into(),
            found: v.type_name().into(),
        }
    }

    /// Names of the attributes of `obj` (`""` = root), sorted.
    pub fn attr_names(&self, obj: &str) -> Result<Vec<String>, H5Error> {
        let mut names: Vec<String> = self.attrs_of(obj)?.into_keys().collect();
        names.sort();
        Ok(names)
    }

    /// String attribute `name` of `obj` (`""` = root); fixed or variable length.
    pub fn attr_str(&self, obj: &str, name: &str) -> Result<String, H5Error> {
        let v = self.attr(obj, name)?;
        match v.as_str() {
            Some(s) => Ok(s.to_string()),
            None => Err(Self::type_err(obj, name, "string", &v)),
        }
    }

    /// Scalar floating-point attribute.
    pub fn attr_f64(&self, obj: &str, name: &str) -> Result<f64, H5Error> {
        let v = self.attr(obj, name)?;
        v.as_f64()
            .ok_or_else(|| Self::type_err(obj, name, "f64", &v))
    }

    /// Scalar integer attribute.
    pub fn attr_i64(&self, obj: &str, name: &str) -> Result<i64, H5Error> {
        let v = self.attr(obj, name)?;
        v.as_i64()
            .ok_or_else(|| Self::type_err(obj, name, "i64", &v))
    }

    /// Floating-point array attribute (a scalar reads as one element).
    pub fn attr_f64_array(&self, obj: &str, name: &str) -> Result<Vec<f64>, H5Error> {
        let v = self.attr(obj, name)?;
        v.to_f64s()
            .ok_or_else(|| Self::type_err(obj, name, "f64 array", &v))
    }

    /// The `"units"` attribute of the dataset at `path`.
    pub fn units(&self, path: &str) -> Result<String, H5Error> {
        self.attr_str(path, UNITS_ATTR)
    }
}
