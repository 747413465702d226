//! The contact map in memory and its HDF5 file (schema in `maps/README.md`).
//!
//! A map may be partial (a shard, or a checkpoint of an interrupted build): `done` marks the
//! contact points that were solved. Merging maps of the same grid and physics takes the
//! union. A map is complete when every point is done; only complete maps are used for
//! simulation.

use super::build::PointResult;
use super::grid::MapGrid;
use super::integrity::{
    self, checksum_f64, checksum_i64, checksum_u8, CHECKSUM_ATTR, CHECKSUM_SCHEME,
    CHECKSUM_SCHEME_ATTR,
};
pub use super::map::{ContactMap, MapError, MapProvenance, DDC_FIELDS, TDC_FIELDS};
use crate::config::Config;
use crate::geometry::GearPair;
use crate::io::h5::{H5Error, H5Reader, H5Writer};
use crate::provenance::{GIT_COMMIT, VERSION};
use crate::stiffness::mesh::MeshStiffness;
use std::path::Path;

/// Version of the file layout; bumped on any incompatible change. 1: load axis as fractions
/// of the operating torque's tooth force (`maps.load_min_fraction`), torque in the physics
/// hash. 2: load axis in newtons (`maps.load_min_n`), torque out of the physics hash.
pub const SCHEMA_VERSION: i64 = 2;

/// The map's root coordinates, which name the dimensions of its datasets: (dataset, the
/// `axes/` dataset holding the same values, its long name there, units, long name).
const MAP_COORDINATES: [(&str, &str, &str, &str, &str); 4] = [
    (
        "speed",
        "speed_rpm",
        "pinion speed axis",
        "rpm",
        "pinion speed",
    ),
    (
        "load",
        "load",
        "tooth-pair normal load axis",
        "N",
        "tooth-pair normal load",
    ),
    (
        "position",
        "position",
        "mesh position axis",
        "m",
        "mesh position s from N1 along the line of action",
    ),
    (
        "crack",
        "crack",
        "crack severity axis",
        "1",
        "crack severity (structural stiffness only)",
    ),
];

/// The CF `long_name` of a contact field ([`TDC_FIELDS`], [`DDC_FIELDS`]).
fn field_long_name(name: &str) -> &'static str {
    match name {
        "h0" => "rigid-body approach h0 of eq. 15",
        "compliance" => "contact compliance dh0/dF, eq. 9",
        "h_c" => "central film thickness",
        "h_min" => "minimum film thickness",
        "h_c_upper" => "largest film over the Hertzian zone",
        "mu" => "signed friction coefficient (friction on the pinion along rolling over the normal force)",
        "p_max" => "maximum pressure",
        "squeeze_damping" => "quasi-static squeeze damping dF/d(dh0/dt)",
        "dynamic_compliance" => "film dynamic compliance at the film match frequency",
        "residual_p" => "pressure residual of eq. 19",
        "residual_w" => "load residual of eq. 19",
        "iterations" => "Newton iterations",
        _ => "",
    }
}

/// Revision of the contact solvers (`crate::ehl`) whose results a map holds; part of the
/// physics hash. Bump it whenever a solver change alters map contents.
/// 1 (absent): up to the dry compliance by finite differences and the film-constant Eyring
/// viscosity. 2: dry contact on its own self-similar grid with the exact compliance; exact
/// Ree-Eyring generalized Reynolds flow and shear stress. 3: the film's dynamic compliance
/// (`dynamic_compliance`) is tabulated. 4: blocked band solves and the transient inexact-Newton
/// forcing term (results move within the solver tolerance; the paper case's DTE RMS by 1e-4).
/// 5: transient steps keep the preconditioner's factorisation across active-set changes
/// (low-rank updates) with a forcing term loosened near convergence (transient results move
/// within the solver tolerance; steady solves bit-identical). 6: the Hertz start spreads its
/// load over at least two node spacings (coarse grids of light loads; steady results of about
/// half the paper map's points move within the solver tolerance, h0 by < 3e-6 relative).
/// 7: the friction integral ends at the film rupture point between grid nodes (the Reynolds
/// condition, `ehl::friction::FilmEnd`) instead of at the first cavitated node: mu
/// no longer steps by ~dx tau / 2 when the rupture crosses a node (up to 3e-5 at light load).
pub const EHL_SOLVER_REVISION: i64 = 7;

/// The physics-relevant part of a configuration as TOML: everything a map depends on
/// (gear, material, lubricant, EHL settings, map axes, the crack's shape), without what it
/// does not (dynamics, simulation, operating speed and torque, crack severity, stiffness
/// sampling, lookup clamping, description): the load axis is in newtons, so one map serves
/// every torque.
pub fn physics_toml(cfg: &Config) -> String {
    let mut v = toml::Value::try_from(cfg).expect("config serialises");
    let t = v.as_table_mut().expect("table");
    // the solver's own revision: maps built by an older solver are refused
    // ("ehl_solver_revision: absent (map) vs N (config)") and the default map is rebuilt
    t.insert(
        "ehl_solver_revision".into(),
        toml::Value::Integer(EHL_SOLVER_REVISION),
    );
    for k in ["description", "dynamics", "stiffness", "simulation"] {
        t.remove(k);
    }
    if let Some(m) = t.get_mut("maps").and_then(|c| c.as_table_mut()) {
        m.remove("clamp"); // how lookups treat the edges, not what the map holds
    }
    if let Some(c) = t.get_mut("crack").and_then(|c| c.as_table_mut()) {
        c.remove("severity");
    }
    if let Some(o) = t.get_mut("operating").and_then(|c| c.as_table_mut()) {
        o.remove("pinion_speed_rpm");
        o.remove("pinion_torque_n_m");
    }
    toml::to_string(&v).expect("serialises")
}

/// blake3 hash of [`physics_toml`].
pub fn physics_hash(cfg: &Config) -> String {
    blake3::hash(physics_toml(cfg).as_bytes())
        .to_hex()
        .to_string()
}

/// Keys whose values differ between two physics TOML texts, "key: a (map) vs b (config)".
pub fn physics_differences(map_toml: &str, cfg_toml: &str) -> Vec<String> {
    fn flatten(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&p, x, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let parse = |s: &str| {
        let mut out = Vec::new();
        if let Ok(v) = s.parse::<toml::Table>() {
            flatten("", &toml::Value::Table(v), &mut out);
        }
        out
    };
    let (a, b) = (parse(map_toml), parse(cfg_toml));
    let mut diffs = Vec::new();
    for (k, va) in &a {
        match b.iter().find(|(kb, _)| kb == k) {
            Some((_, vb)) if vb == va => {}
            Some((_, vb)) => diffs.push(format!("{k}: {va} (map) vs {vb} (config)")),
            None => diffs.push(format!("{k}: {va} (map) vs absent (config)")),
        }
    }
    for (k, vb) in &b {
        if !a.iter().any(|(ka, _)| ka == k) {
            diffs.push(format!("{k}: absent (map) vs {vb} (config)"));
        }
    }
    diffs
}

fn now_unix_s() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0)
}

impl ContactMap {
    /// An empty map (nothing solved) for `cfg`, with the structural stiffness filled in.
    pub fn empty(cfg: &Config, pair: &GearPair) -> Result<Self, MapError> {
        let grid = MapGrid::from_config(cfg, pair);
        let n = grid.contact_points();
        let nd = grid.loads_n.len() * grid.positions_m.len();
        let mut k_li = Vec::with_capacity(grid.cracks.len() * grid.positions_m.len());
        for &crack in &grid.cracks {
            let m = MeshStiffness::from_config(cfg, crack)?;
            for &s in &grid.positions_m {
                let s = s.clamp(pair.s_start_m, pair.s_end_m);
                k_li.push(m.k_li_n_per_m(s, crack > 0.0).map_err(crate::Error::from)?);
            }
        }
        Ok(Self {
            tdc: vec![vec![f64::NAN; n]; TDC_FIELDS.len()],
            tdc_ok: vec![0; n],
            ddc: vec![vec![f64::NAN; nd]; DDC_FIELDS.len()],
            ddc_ok: vec![0; nd],
            done: vec![0; n],
            failures: Vec::new(),
            k_li,
            provenance: MapProvenance {
                program: format!("tribogear {VERSION}"),
                git_commit: GIT_COMMIT.to_string(),
                config_toml: cfg.canonical_toml(),
                physics_hash: physics_hash(cfg),
                physics_toml: physics_toml(cfg),
                solver_settings: serde_json::to_string(&crate::contact::solver_settings(cfg))
                    .expect("serialises"),
                created_unix_s: now_unix_s(),
                build_wall_s: 0.0,
            },
            grid,
        })
    }

    /// Build the map of `cfg` in memory (all points, or only `indices`), in parallel, without
    /// progress or checkpoints: for tests, benchmarks and small maps. The `maps build`
    /// command adds the progress bar, checkpoints and the atomic file around the same solves.
    pub fn build_in_memory(cfg: &Config, indices: Option<&[usize]>) -> Result<Self, MapError> {
        let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
        let map = Self::empty(cfg, &pair)?;
        let todo = indices
            .map(<[usize]>::to_vec)
            .unwrap_or_else(|| map.missing());
        let grid = map.grid.clone();
        let shared = std::sync::Mutex::new(map);
        super::build::solve_points(
            &super::build::PointSolver::new(cfg, &pair),
            &grid,
            &todo,
            |r| {
                shared
                    .lock()
                    .expect("no panics while holding the lock")
                    .insert(&r)
            },
        );
        let mut map = shared
            .into_inner()
            .expect("no panics while holding the lock");
        map.failures.sort();
        Ok(map)
    }

    /// Record one solved point.
    pub fn insert(&mut self, r: &PointResult) {
        let i = r.index;
        self.done[i] = 1;
        let lubricated = r.lubricated.as_ref().map(|p| {
            [
                p.h0_m,
                p.compliance_m_per_n,
                p.h_c_m,
                p.h_min_m,
                p.h_c_upper_m,
                p.mu,
                p.p_max_pa,
                p.squeeze_damping_n_s_per_m,
                p.dynamic_compliance_m_per_n,
                p.residual_p,
                p.residual_w,
                p.iterations as f64,
            ]
        });
        let slot = Slot {
            fields: &mut self.tdc,
            names: &TDC_FIELDS,
            ok: &mut self.tdc_ok,
            failures: &mut self.failures,
            kind: "lubricated",
        };
        slot.record(i, i, lubricated);
        if let Some(d) = &r.dry {
            let (_, j, k) = self.grid.unflat(i);
            let di = j * self.grid.positions_m.len() + k;
            let slot = Slot {
                fields: &mut self.ddc,
                names: &DDC_FIELDS,
                ok: &mut self.ddc_ok,
                failures: &mut self.failures,
                kind: "dry",
            };
            slot.record(
                i,
                di,
                d.as_ref()
                    .map(|p| [p.h0_m, p.compliance_m_per_n, p.p_max_pa]),
            );
        }
    }

    /// Points not yet solved.
    pub fn missing(&self) -> Vec<usize> {
        (0..self.done.len())
            .filter(|&i| self.done[i] == 0)
            .collect()
    }

    /// Error unless every point is solved and none failed.
    pub fn require_complete(&self) -> Result<(), MapError> {
        let missing = self.done.iter().filter(|d| **d == 0).count();
        let failed = self.failures.len();
        if missing == 0 && failed == 0 {
            Ok(())
        } else {
            Err(MapError::Incomplete {
                missing,
                total: self.done.len(),
                failed,
                first_failure: self
                    .failures
                    .first()
                    .map(|f| f.1.clone())
                    .unwrap_or_else(|| "none".into()),
            })
        }
    }

    /// Error unless the map was built for the physics of `cfg`, naming what differs.
    pub fn check_physics(&self, cfg: &Config, path: &str) -> Result<(), MapError> {
        if self.provenance.physics_hash == physics_hash(cfg) {
            return Ok(());
        }
        let d = physics_differences(&self.provenance.physics_toml, &physics_toml(cfg));
        Err(MapError::PhysicsMismatch {
            path: path.to_string(),
            differences: if d.is_empty() {
                "physics hash differs".into()
            } else {
                d.join("; ")
            },
        })
    }

    /// Union of `other`'s solved points into `self` (same grid and physics required).
    pub fn merge(&mut self, other: &ContactMap) -> Result<(), MapError> {
        if self.grid != other.grid {
            return Err(MapError::Incompatible(
                "the maps have different axes".into(),
            ));
        }
        if self.provenance.physics_hash != other.provenance.physics_hash {
            let d = physics_differences(
                &self.provenance.physics_toml,
                &other.provenance.physics_toml,
            );
            return Err(MapError::Incompatible(format!(
                "different physics: {}",
                d.join("; ")
            )));
        }
        let np = self.grid.positions_m.len();
        for i in 0..self.done.len() {
            if other.done[i] == 0 {
                continue;
            }
            if self.done[i] != 0 {
                continue; // already here (identical by determinism)
            }
            self.done[i] = 1;
            self.tdc_ok[i] = other.tdc_ok[i];
            for (a, b) in self.tdc.iter_mut().zip(&other.tdc) {
                a[i] = b[i];
            }
            let (is, j, k) = self.grid.unflat(i);
            if is == 0 {
                let di = j * np + k;
                self.ddc_ok[di] = other.ddc_ok[di];
                for (a, b) in self.ddc.iter_mut().zip(&other.ddc) {
                    a[di] = b[di];
                }
            }
        }
        for f in &other.failures {
            if !self.failures.iter().any(|g| g.0 == f.0 && g.1 == f.1) {
                self.failures.push(f.clone());
            }
        }
        self.failures.sort();
        self.provenance.build_wall_s += other.provenance.build_wall_s;
        Ok(())
    }

    /// Combined stiffness k_e = 1/(1/k_li + dh0/dF) (eq. 10) on [crack, load, position] for
    /// the dry contact, and on [speed, crack, load, position] for the lubricated one (N/m).
    pub fn equivalent_stiffness(&self) -> (Vec<f64>, Vec<f64>) {
        let g = &self.grid;
        let (ns, nl, np, nc) = (
            g.speeds_rpm.len(),
            g.loads_n.len(),
            g.positions_m.len(),
            g.cracks.len(),
        );
        let mut dry = Vec::with_capacity(nc * nl * np);
        for c in 0..nc {
            for j in 0..nl {
                for k in 0..np {
                    dry.push(1.0 / (1.0 / self.k_li[c * np + k] + self.ddc[1][j * np + k]));
                }
            }
        }
        let mut lub = Vec::with_capacity(ns * nc * nl * np);
        for i in 0..ns {
            for c in 0..nc {
                for j in 0..nl {
                    for k in 0..np {
                        lub.push(
                            1.0 / (1.0 / self.k_li[c * np + k] + self.tdc[1][g.flat(i, j, k)]),
                        );
                    }
                }
            }
        }
        (dry, lub)
    }

    /// Write to `path` atomically (temporary name, then rename). Every dataset carries its
    /// blake3 checksum (attribute [`CHECKSUM_ATTR`]), tested when the map is read.
    pub fn write(&self, path: &Path) -> Result<(), MapError> {
        let g = &self.grid;
        let (ns, nl, np, nc) = (
            g.speeds_rpm.len(),
            g.loads_n.len(),
            g.positions_m.len(),
            g.cracks.len(),
        );
        let mut w = Summed(H5Writer::new());
        let p = &self.provenance;
        let a = &mut w.0;
        a.attr_str("/", "format", "tribogear contact map")?;
        a.attr_i64("/", "schema_version", SCHEMA_VERSION)?;
        a.attr_str("/", "program", &p.program)?;
        a.attr_str("/", "git_commit", &p.git_commit)?;
        a.attr_str("/", "config_toml", &p.config_toml)?;
        a.attr_str("/", "physics_hash", &p.physics_hash)?;
        a.attr_str("/", "physics_toml", &p.physics_toml)?;
        a.attr_str("/", "solver_settings", &p.solver_settings)?;
        a.attr_i64("/", "created_unix_s", p.created_unix_s)?;
        a.attr_f64("/", "build_wall_s", p.build_wall_s)?;
        a.attr_str("/", "axis_order_contact", "speed, load, position")?;
        a.attr_str("/", "axis_order_dry", "load, position")?;
        a.attr_str("/", CHECKSUM_SCHEME_ATTR, CHECKSUM_SCHEME)?;
        w.f64("axes/speed_rpm", &g.speeds_rpm, &[ns], "rpm")?;
        w.f64("axes/load", &g.loads_n, &[nl], "N")?;
        w.f64("axes/position", &g.positions_m, &[np], "m")?;
        w.f64("axes/crack", &g.cracks, &[nc], "1")?;
        // the axes once more as the root's coordinates, which name the dimensions of every
        // dataset (docs/schema.md, "Map file"); `axes/` stays for the readers that use it
        for (coord, axis, v, units, long_name) in MAP_COORDINATES {
            let data = match axis {
                "speed_rpm" => &g.speeds_rpm,
                "load" => &g.loads_n,
                "position" => &g.positions_m,
                _ => &g.cracks,
            };
            w.f64(coord, data, &[data.len()], units)?;
            w.0.coordinate(coord, long_name)?;
            // not marked with dims: `axes/load`, `axes/position`, `axes/crack` are named like
            // their coordinate, which names their dimension for h5netcdf already, and marking
            // them would make each a dimension of `axes/` that hides the root's of that name
            w.0.attr_str(&format!("axes/{axis}"), "long_name", v)?;
        }
        let (contact, dry) = (["speed", "load", "position"], ["load", "position"]);
        for ((name, units), data) in TDC_FIELDS.iter().zip(&self.tdc) {
            let ds = format!("tdc/{name}");
            w.f64(&ds, data, &[ns, nl, np], units)?;
            w.0.dims(
                &ds,
                &contact,
                &format!("lubricated contact: {}", field_long_name(name)),
            )?;
        }
        let k_c: Vec<f64> = self.tdc[1].iter().map(|c| 1.0 / c).collect();
        w.f64("tdc/k_c", &k_c, &[ns, nl, np], "N/m")?;
        w.0.dims(
            "tdc/k_c",
            &contact,
            "lubricated contact: contact stiffness 1/compliance",
        )?;
        w.u8("tdc/ok", &self.tdc_ok, &[ns, nl, np])?;
        w.0.dims(
            "tdc/ok",
            &contact,
            "lubricated contact: 1 = the EHL solve converged",
        )?;
        for ((name, units), data) in DDC_FIELDS.iter().zip(&self.ddc) {
            let ds = format!("ddc/{name}");
            w.f64(&ds, data, &[nl, np], units)?;
            w.0.dims(
                &ds,
                &dry,
                &format!("dry contact: {}", field_long_name(name)),
            )?;
        }
        let k_c: Vec<f64> = self.ddc[1].iter().map(|c| 1.0 / c).collect();
        w.f64("ddc/k_c", &k_c, &[nl, np], "N/m")?;
        w.0.dims(
            "ddc/k_c",
            &dry,
            "dry contact: contact stiffness 1/compliance",
        )?;
        w.u8("ddc/ok", &self.ddc_ok, &[nl, np])?;
        w.0.dims("ddc/ok", &dry, "dry contact: 1 = the dry solve converged")?;
        w.u8("done", &self.done, &[ns, nl, np])?;
        w.0.dims(
            "done",
            &contact,
            "1 = map point solved (partial maps: shards, checkpoints)",
        )?;
        w.f64("structure/k_li", &self.k_li, &[nc, np], "N/m")?;
        w.0.dims(
            "structure/k_li",
            &["crack", "position"],
            "load-independent tooth-pair stiffness k_li of eq. 10",
        )?;
        let (ke_dry, ke_lub) = self.equivalent_stiffness();
        w.f64("ddc/k_e", &ke_dry, &[nc, nl, np], "N/m")?;
        w.0.dims(
            "ddc/k_e",
            &["crack", "load", "position"],
            "dry contact: equivalent pair stiffness 1/(1/k_li + compliance), eq. 10",
        )?;
        w.f64("tdc/k_e", &ke_lub, &[ns, nc, nl, np], "N/m")?;
        w.0.dims(
            "tdc/k_e",
            &["speed", "crack", "load", "position"],
            "lubricated contact: equivalent pair stiffness 1/(1/k_li + compliance), eq. 10",
        )?;
        let idx: Vec<i64> = self.failures.iter().map(|f| f.0 as i64).collect();
        w.0.dataset_i64("failures/index", &idx, &[idx.len()], "1")?;
        w.0.attr_str("failures/index", CHECKSUM_ATTR, &checksum_i64(&idx))?;
        w.0.coordinate(
            "failures/index",
            "flat index (speed, load, position; row-major) of a failed lubricated point",
        )?;
        let msgs: Vec<String> = self.failures.iter().map(|f| f.1.clone()).collect();
        w.0.attr_str("failures/index", "messages", &msgs.join("\n"))?;
        w.0.write_atomic(path)?;
        Ok(())
    }

    /// Read from `path`, checking format, schema, every dataset's checksum and the map's
    /// contents ([`integrity::validate`]).
    pub fn read(path: &Path) -> Result<Self, MapError> {
        Self::read_with(path, true)
    }

    /// As [`ContactMap::read`]; `verify_checksums = false` skips the checksum test (the
    /// structural and finiteness checks always run). Maps written before checksums existed
    /// are read without it.
    pub fn read_with(path: &Path, verify_checksums: bool) -> Result<Self, MapError> {
        let r = H5Reader::open(path)?;
        let name = path.display().to_string();
        let format = r.attr_str("/", "format").unwrap_or_default();
        let schema = r.attr_i64("/", "schema_version").unwrap_or(-1);
        let physics = r.attr_str("/", "physics_toml").unwrap_or_default();
        if format == "tribogear contact map"
            && (schema == 1 || (schema == SCHEMA_VERSION && physics.contains("load_min_fraction")))
        {
            return Err(MapError::OldSchema {
                path: name,
                found: schema,
                expected: SCHEMA_VERSION,
                why: "load axis as fractions of the operating torque's tooth force, \
                      maps.load_min_fraction / load_max_fraction"
                    .into(),
            });
        }
        if format != "tribogear contact map" || schema != SCHEMA_VERSION {
            return Err(MapError::Schema {
                path: name,
                expected: SCHEMA_VERSION,
                found: format!("format '{format}', schema {schema}"),
            });
        }
        let verify = verify_checksums && r.attr_str("/", CHECKSUM_SCHEME_ATTR).is_ok();
        let check = |ds: &str, computed: String| -> Result<(), MapError> {
            if !verify {
                return Ok(());
            }
            let stored = r
                .attr_str(ds, CHECKSUM_ATTR)
                .unwrap_or_else(|_| "(none)".into());
            if stored == computed {
                Ok(())
            } else {
                Err(MapError::Checksum {
                    path: name.clone(),
                    dataset: ds.to_string(),
                    stored,
                    computed,
                })
            }
        };
        let shaped = |ds: &str, shape: &[usize], expected: &[usize]| -> Result<(), MapError> {
            if shape == expected {
                Ok(())
            } else {
                Err(MapError::Invalid {
                    path: name.clone(),
                    dataset: ds.to_string(),
                    index: String::new(),
                    problem: format!("has shape {shape:?}, the axes need {expected:?}"),
                })
            }
        };
        let f64_at = |ds: &str, expected: Option<&[usize]>| -> Result<Vec<f64>, MapError> {
            let (v, shape) = r.dataset_f64(ds)?;
            if let Some(e) = expected {
                shaped(ds, &shape, e)?;
            } else if shape.len() != 1 {
                shaped(ds, &shape, &[v.len()])?;
            }
            check(ds, checksum_f64(&v))?;
            Ok(v)
        };
        let u8_at = |ds: &str, expected: &[usize]| -> Result<Vec<u8>, MapError> {
            let (v, shape) = r.dataset_u8(ds)?;
            shaped(ds, &shape, expected)?;
            check(ds, checksum_u8(&v))?;
            Ok(v)
        };
        let grid = MapGrid {
            speeds_rpm: f64_at("axes/speed_rpm", None)?,
            loads_n: f64_at("axes/load", None)?,
            positions_m: f64_at("axes/position", None)?,
            cracks: f64_at("axes/crack", None)?,
        };
        let (ns, nl, np, nc) = (
            grid.speeds_rpm.len(),
            grid.loads_n.len(),
            grid.positions_m.len(),
            grid.cracks.len(),
        );
        let (contact, dry) = ([ns, nl, np], [nl, np]);
        let mut tdc = Vec::new();
        for (f, _) in TDC_FIELDS {
            tdc.push(f64_at(&format!("tdc/{f}"), Some(&contact))?);
        }
        let mut ddc = Vec::new();
        for (f, _) in DDC_FIELDS {
            ddc.push(f64_at(&format!("ddc/{f}"), Some(&dry))?);
        }
        if verify {
            // derived datasets (for other readers of the file): checksums only
            f64_at("tdc/k_c", Some(&contact))?;
            f64_at("ddc/k_c", Some(&dry))?;
            f64_at("ddc/k_e", Some(&[nc, nl, np]))?;
            f64_at("tdc/k_e", Some(&[ns, nc, nl, np]))?;
            // the root coordinates (maps written before they existed have none)
            for (coord, ..) in MAP_COORDINATES.iter().filter(|c| r.has(c.0)) {
                f64_at(coord, None)?;
            }
        }
        let idx = r.dataset_i64("failures/index")?.0;
        check("failures/index", checksum_i64(&idx))?;
        let msgs = r.attr_str("failures/index", "messages")?;
        let failures = idx
            .iter()
            .zip(msgs.split('\n'))
            .map(|(i, m)| (usize::try_from(*i).unwrap_or(usize::MAX), m.to_string()))
            .collect();
        let map = Self {
            tdc,
            tdc_ok: u8_at("tdc/ok", &contact)?,
            ddc,
            ddc_ok: u8_at("ddc/ok", &dry)?,
            done: u8_at("done", &contact)?,
            failures,
            k_li: f64_at("structure/k_li", Some(&[nc, np]))?,
            provenance: MapProvenance {
                program: r.attr_str("/", "program")?,
                git_commit: r.attr_str("/", "git_commit")?,
                config_toml: r.attr_str("/", "config_toml")?,
                physics_hash: r.attr_str("/", "physics_hash")?,
                physics_toml: r.attr_str("/", "physics_toml")?,
                solver_settings: r.attr_str("/", "solver_settings")?,
                created_unix_s: r.attr_i64("/", "created_unix_s")?,
                build_wall_s: r.attr_f64("/", "build_wall_s")?,
            },
            grid,
        };
        integrity::validate(&map, &name)?;
        Ok(map)
    }
}

/// The datasets of one contact kind (lubricated or dry) that [`ContactMap::insert`] fills.
struct Slot<'a> {
    fields: &'a mut [Vec<f64>],
    names: &'a [(&'a str, &'a str)],
    ok: &'a mut [u8],
    failures: &'a mut Vec<(usize, String)>,
    kind: &'static str,
}

impl Slot<'_> {
    /// Store the solution `vals` of point `i` at `at`, or record the failure: the solver's
    /// error, or a value that is not finite (a failed point, never a solved one).
    fn record<const N: usize>(self, i: usize, at: usize, vals: Result<[f64; N], &String>) {
        let kind = self.kind;
        let vals = vals.map_err(|m| format!("{kind}: {m}")).and_then(|v| {
            match v.iter().position(|x| !x.is_finite()) {
                Some(q) => Err(format!("{kind}: non-finite {} = {}", self.names[q].0, v[q])),
                None => Ok(v),
            }
        });
        match vals {
            Ok(v) => {
                for (f, x) in self.fields.iter_mut().zip(v) {
                    f[at] = x;
                }
                self.ok[at] = 1;
            }
            Err(m) => {
                self.ok[at] = 0;
                self.failures.push((i, m));
            }
        }
    }
}

/// An [`H5Writer`] whose dataset writes also store the dataset's checksum.
struct Summed(H5Writer);

impl Summed {
    fn f64(&mut self, ds: &str, v: &[f64], shape: &[usize], units: &str) -> Result<(), H5Error> {
        self.0.dataset_f64(ds, v, shape, units)?;
        self.0.attr_str(ds, CHECKSUM_ATTR, &checksum_f64(v))
    }

    fn u8(&mut self, ds: &str, v: &[u8], shape: &[usize]) -> Result<(), H5Error> {
        self.0.dataset_u8(ds, v, shape, "1")?;
        self.0.attr_str(ds, CHECKSUM_ATTR, &checksum_u8(v))
    }
}
