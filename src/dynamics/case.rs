//! One simulation case assembled from the configuration: plant, mesh law of the chosen
//! contact model (paper section 4), time integration, and the recorded window. The time loop
//! is generic over the pair law, so every model runs the same monomorphised code.

use super::laws::{
    mesh_damping_n_s_per_m, plant_from_config, HertzLaw, LightLoad, MapLaw, StiffnessTable,
    SurrogateFilm,
};
pub use super::linearise::{static_sharing, SharingError};
use super::mesh::{GearMesh, PairLaw};
use super::model::{MeshLaw, Plant};
use super::profile::Profile;
use super::run::{profile_start, run, run_profile, static_start, Record, RunSettings};
use crate::config::{Config, ContactModel};
use crate::geometry::{rpm_to_rad_s, GearPair};
use crate::maps::{ContactMap, MapLookup};
use crate::stiffness::mesh::MeshStiffness;
use std::sync::Arc;

/// Points of the structural stiffness table along the path of contact.
pub const TABLE_POINTS: usize = 2049;

/// Result of a simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Recorded window.
    pub record: Record,
    /// Time-integration settings used.
    pub settings: RunSettings,
    /// Mean healthy mesh stiffness used for damping and the start (N/m).
    pub k_mean_n_per_m: f64,
    /// Mean mesh stiffness of the simulated contact model at the static load
    /// ([`static_mesh_stiffness`], N/m): the linearisation its modes belong to.
    pub k_model_mean_n_per_m: f64,
    /// The plant.
    pub plant: Plant,
    /// Wall time of the time loop (s).
    pub wall_s: f64,
}

/// Errors of a case.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// Model set-up failed.
    #[error(transparent)]
    Model(#[from] crate::Error),
    /// The map is unusable.
    #[error(transparent)]
    Map(#[from] crate::maps::MapError),
    /// Time integration failed.
    #[error(transparent)]
    Dynamics(#[from] super::newmark::DynamicsError),
    /// The model needs a map and none was given.
    #[error("contact model {0} needs a contact map")]
    NeedsMap(ContactModel),
    /// Static load sharing failed.
    #[error("static load sharing failed: {0}")]
    StaticSharing(#[from] SharingError),
    /// The map's pair law cannot be built.
    #[error(transparent)]
    Law(#[from] super::laws::LawError),
    /// A pair's film at the onset force is as thick as the backlash (eq. 2 has no free play).
    #[error("the film gap at which a pair starts to carry load ({film_m:e} m at dynamics.contact_onset_force_n = {onset_n} N) is not below gear.backlash_m = {backlash_m:e} m: raise the onset force")]
    OnsetFilmExceedsBacklash {
        /// Largest onset film gap (m).
        film_m: f64,
        /// Onset force (N).
        onset_n: f64,
        /// Backlash (m).
        backlash_m: f64,
    },
}

/// What the cases of one study share, built once and reused: the structural stiffness of a
/// crack severity (tooth models, the k_li table), the mean healthy mesh stiffness, and the map
/// laws of a (crack, contact) pair over one map. A dataset or sweep runs many simulations that
/// differ only in speed, torque or window; each would otherwise rebuild these (on the envelope
/// map about 0.25 s of CPU per simulation, more than four revolutions of the time loop). The
/// reuse changes no number: entries are keyed by the whole configuration but the operating
/// point and the simulation window (which none of them reads), and a cached map law is
/// cloned and moved to the case's speed, which answers as a law built there bit for bit
/// (tests/maps_speed.rs, `a_law_with_a_speed_history_equals_a_fresh_law_bit_for_bit`).
/// Thread-safe: each entry is built once, by the first case that needs it.
pub struct CaseCache<'m> {
    map: Option<&'m ContactMap>,
    structures: Keyed<(MeshStiffness, StiffnessTable)>,
    k_means: Keyed<f64>,
    /// (behind a lock: a law's memos are cells, so a law is Send but not Sync; it is only
    /// cloned from there)
    laws: Keyed<std::sync::Mutex<MapLaw>>,
    /// The lubricated and the dry view of the map (their tables shared by every law's clone).
    lookups: Keyed<std::sync::Mutex<MapLookup>>,
}

/// Entries by key, each behind its own lock so that different keys build in parallel.
type Keyed<V> =
    std::sync::Mutex<std::collections::HashMap<String, Arc<std::sync::Mutex<Option<Arc<V>>>>>>;

impl<'m> CaseCache<'m> {
    /// An empty cache for cases over `map` (`None`: models without a map only).
    pub fn new(map: Option<&'m ContactMap>) -> Self {
        Self {
            map,
            structures: Default::default(),
            k_means: Default::default(),
            laws: Default::default(),
            lookups: Default::default(),
        }
    }

    /// The map of the cases.
    pub fn map(&self) -> Option<&'m ContactMap> {
        self.map
    }

    /// Number of map laws built so far (each is built once per key).
    pub fn laws_built(&self) -> usize {
        let m = self.laws.lock().expect("case cache lock");
        m.values()
            .filter(|slot| slot.lock().expect("case cache slot").is_some())
            .count()
    }
}

/// The entry of `key` in `m`, built by `build` if it is not there yet.
fn cached<V>(
    m: &Keyed<V>,
    key: String,
    build: impl FnOnce() -> Result<V, CaseError>,
) -> Result<Arc<V>, CaseError> {
    let slot = m
        .lock()
        .expect("case cache lock")
        .entry(key)
        .or_default()
        .clone();
    let mut entry = slot.lock().expect("case cache slot");
    if let Some(v) = &*entry {
        return Ok(v.clone());
    }
    let v = Arc::new(build()?);
    *entry = Some(v.clone());
    Ok(v)
}

/// The configuration as a cache key, without what no cached entry reads: the operating point
/// (speed, torque) and the simulation section (model, step, window).
fn case_key(cfg: &Config) -> String {
    let mut c = cfg.clone();
    c.operating.pinion_speed_rpm = 0.0;
    c.operating.pinion_torque_n_m = 0.0;
    c.simulation.model = ContactModel::Hertz;
    c.simulation.steps_per_mesh = 0;
    c.simulation.transient_revolutions = 0.0;
    c.simulation.revolutions = 0.0;
    serde_json::to_string(&c).expect("a configuration serialises")
}

/// The traditional model's pair stiffness: the dry contact stiffness at the quasi-static tooth
/// force of the static load sharing, in series with k_li, tabulated along the path for the
/// healthy and the cracked tooth (each with healthy neighbours) and fixed for the run.
fn traditional_table(
    pair: &GearPair,
    table: &StiffnessTable,
    dry: &MapLaw,
    force_n: f64,
) -> Result<StiffnessTable, SharingError> {
    let mut healthy = Vec::new();
    let mut cracked = Vec::new();
    for s in table.positions_m() {
        // the pinion angle at which tooth 0 sits at s
        let theta = (s - pair.s_start_m) / pair.pinion.base_m;
        for (crack, out) in [(None, &mut healthy), (Some(0), &mut cracked)] {
            let shares = static_sharing(pair, dry, crack, theta, force_n)?;
            let slot = pair
                .pairs_in_contact(theta)
                .iter()
                .position(|p| p.is_some_and(|p| p.pinion_tooth == 0))
                .unwrap_or(0);
            let f = shares[slot].0;
            let c = dry.lookup.sample(f.max(dry.lookup.load_range_n().0), s)?;
            let k_li = table.k_li_n_per_m(s, crack.is_some());
            out.push(1.0 / (1.0 / k_li + c.compliance_m_per_n));
        }
    }
    Ok(table.with_values(healthy, cracked))
}

/// The pair law of a contact model, one of two types: a linear tabulated stiffness (hertz,
/// traditional) or the map law (tdc, ddc).
enum ModelLaw {
    Table(HertzLaw),
    Map(Box<MapLaw>),
}

/// The pair law `cfg.simulation.model` runs with on the structure of `cs` (built from `cfg`):
/// the constant Hertz contact, the traditional table (dry contact stiffness fixed at the
/// quasi-static tooth force T_p / r_bp), or the map law. `map` is needed except for `hertz`.
fn model_law(cache: &CaseCache, cfg: &Config, cs: &CaseSetup) -> Result<ModelLaw, CaseError> {
    let model = cfg.simulation.model;
    let mu = cfg.dynamics.dry_friction_coefficient;
    let map_law = |table: &StiffnessTable, lubricated: bool| -> Result<MapLaw, CaseError> {
        let map = cache.map.ok_or(CaseError::NeedsMap(model))?;
        map.check_physics(cfg, "(given map)")?;
        let key = format!("{}|lubricated={lubricated}", case_key(cfg));
        let built = cached(&cache.laws, key, || {
            // the lookup's tables do not depend on the crack: one copy for all laws
            let clamp = cfg.maps.clamp;
            let key = format!("lubricated={lubricated}|clamp={clamp}");
            let rpm = cfg.operating.pinion_speed_rpm;
            let lookup = cached(&cache.lookups, key, || {
                Ok(std::sync::Mutex::new(MapLookup::new(
                    map, rpm, lubricated, clamp,
                )?))
            })?;
            let mut lookup = lookup.lock().expect("cached lookup").clone();
            lookup.set_speed_rpm(rpm)?;
            map_law_over(cfg, lookup, table.clone(), lubricated).map(std::sync::Mutex::new)
        })?;
        let mut law = built.lock().expect("cached law").clone();
        let rpm = cfg.operating.pinion_speed_rpm;
        // the lookup first: outside the map's speeds it fails as a law built there would
        law.lookup.set_speed_rpm(rpm)?;
        law.set_speed_rpm(rpm)?;
        Ok(law)
    };
    Ok(match model {
        ContactModel::Hertz => ModelLaw::Table(HertzLaw {
            table: cs.table.clone(),
            hertz_n_per_m: cs.structure.hertz_n_per_m,
            mu,
        }),
        ContactModel::Traditional => {
            let dry = map_law(&cs.table, false)?;
            let f_static = cfg.operating.pinion_torque_n_m / cs.pair.pinion.base_m;
            ModelLaw::Table(HertzLaw {
                table: traditional_table(&cs.pair, &cs.table, &dry, f_static)?,
                hertz_n_per_m: f64::INFINITY,
                mu,
            })
        }
        ContactModel::Ddc | ContactModel::Tdc => {
            ModelLaw::Map(Box::new(map_law(&cs.table, model == ContactModel::Tdc)?))
        }
    })
}

/// The time loop of case `cs` (built from `cfg`) with pair law `law`: from the static start
/// (under the profile's first torque if there is one), the whole run recorded as its settings
/// say; the record and the loop's wall time (s).
fn integrate<P: PairLaw>(
    cfg: &Config,
    cs: &CaseSetup,
    profile: Option<&Arc<Profile>>,
    law: P,
    progress: impl FnMut(u64, u64),
) -> Result<(Record, f64), CaseError>
where
    GearMesh<P>: MeshLaw,
{
    let (plant, k_mean, backlash) = (&cs.plant, cs.k_mean_n_per_m, cfg.gear.backlash_m);
    let mut mesh = cs.mesh(cfg, law);
    let t0 = std::time::Instant::now();
    let rec = match profile {
        None => {
            let start = static_start(plant, k_mean, backlash);
            run(plant, &mut mesh, &cs.settings, start, progress)?
        }
        Some(p) => {
            let start = profile_start(plant, p, k_mean, backlash);
            mesh.follow(p.clone());
            run_profile(plant, &mut mesh, p, cs.settings.dt_s(), start, progress)?
        }
    };
    Ok((rec, t0.elapsed().as_secs_f64()))
}

/// The run settings of a profile run: the fixed step from the profile's highest mesh frequency
/// (`simulation.steps_per_mesh` steps per mesh period there), no discarded start-up, the whole
/// profile recorded (`revolutions` is its length in revolutions at the top speed).
pub fn profile_settings(cfg: &Config, profile: &Profile) -> RunSettings {
    let omega = rpm_to_rad_s(profile.speed_range_rpm().1);
    RunSettings {
        omega_pinion_rad_s: omega,
        teeth_pinion: cfg.gear.teeth_pinion,
        steps_per_mesh: cfg.simulation.steps_per_mesh,
        transient_revolutions: 0.0,
        revolutions: profile.duration_s() * omega / std::f64::consts::TAU,
    }
}

/// Everything a case needs before the time loop, from the configuration: structure, plant,
/// integration settings and mesh constants. Shared by [`simulate`] and the check mode.
#[derive(Debug, Clone)]
pub struct CaseSetup {
    /// Pair geometry.
    pub pair: GearPair,
    /// Structural stiffness model at the case's crack severity.
    pub structure: MeshStiffness,
    /// Tabulated k_li(s) of the healthy and the cracked pair.
    pub table: StiffnessTable,
    /// Mean healthy mesh stiffness (N/m): damping and the static start.
    pub k_mean_n_per_m: f64,
    /// Linear part of eqs. 1a-1f.
    pub plant: Plant,
    /// Time-integration settings.
    pub settings: RunSettings,
    /// Mesh damping c_m (N s/m).
    pub mesh_damping_n_s_per_m: f64,
    /// Cracked pinion tooth (None: healthy).
    pub cracked_tooth: Option<u32>,
}

impl CaseSetup {
    /// Set up the case of `cfg`.
    pub fn new(cfg: &Config) -> Result<Self, CaseError> {
        Self::new_in(&CaseCache::new(None), cfg)
    }

    /// [`Self::new`] with the structure and the mean healthy stiffness from `cache`.
    pub fn new_in(cache: &CaseCache, cfg: &Config) -> Result<Self, CaseError> {
        let built = cached(&cache.structures, case_key(cfg), || {
            let structure = MeshStiffness::from_config(cfg, cfg.crack.severity)?;
            let table =
                StiffnessTable::new(&structure, TABLE_POINTS).map_err(crate::Error::from)?;
            Ok((structure, table))
        })?;
        let (structure, table) = (built.0.clone(), built.1.clone());
        let pair = structure.pair.clone();
        let mut healthy = cfg.clone();
        healthy.crack.severity = 0.0;
        let k_mean = *cached(&cache.k_means, case_key(&healthy), || {
            Ok(MeshStiffness::from_config(cfg, 0.0)?
                .revolution(cfg.stiffness.samples_per_mesh)
                .map_err(crate::Error::from)?
                .stats()
                .mean)
        })?;
        let plant = plant_from_config(cfg, &pair, k_mean);
        let settings = RunSettings {
            omega_pinion_rad_s: rpm_to_rad_s(cfg.operating.pinion_speed_rpm),
            teeth_pinion: pair.pinion.teeth,
            steps_per_mesh: cfg.simulation.steps_per_mesh,
            transient_revolutions: cfg.simulation.transient_revolutions,
            revolutions: cfg.simulation.revolutions,
        };
        Ok(Self {
            mesh_damping_n_s_per_m: mesh_damping_n_s_per_m(cfg, &pair, k_mean),
            cracked_tooth: (cfg.crack.severity > 0.0).then_some(0),
            pair,
            structure,
            table,
            k_mean_n_per_m: k_mean,
            plant,
            settings,
        })
    }

    /// The gear mesh over `law` with this case's constants.
    pub fn mesh<P: PairLaw>(&self, cfg: &Config, law: P) -> GearMesh<P> {
        GearMesh::new(
            self.pair.clone(),
            law,
            self.settings.omega_pinion_rad_s,
            cfg.gear.backlash_m,
            self.mesh_damping_n_s_per_m,
            self.cracked_tooth,
        )
    }
}

/// The map law of the DDC (`lubricated = false`) or TDC model over `map`, after checking that
/// the map was built for the physics of `cfg`.
pub fn map_law(
    cfg: &Config,
    map: &ContactMap,
    table: StiffnessTable,
    lubricated: bool,
) -> Result<MapLaw, CaseError> {
    map.check_physics(cfg, "(given map)")?;
    let lookup = MapLookup::new(
        map,
        cfg.operating.pinion_speed_rpm,
        lubricated,
        cfg.maps.clamp,
    )?;
    map_law_over(cfg, lookup, table, lubricated)
}

/// [`map_law`] over `lookup` (a view of the map of `cfg`, lubricated or dry as `lubricated`
/// says, at the speed of `cfg`).
fn map_law_over(
    cfg: &Config,
    lookup: MapLookup,
    table: StiffnessTable,
    lubricated: bool,
) -> Result<MapLaw, CaseError> {
    let pair = GearPair::from_config(cfg).map_err(crate::Error::from)?;
    let law = MapLaw::new(
        lookup,
        table,
        (!lubricated).then_some(cfg.dynamics.dry_friction_coefficient),
        &LightLoad::from_config(cfg, &pair),
    )?
    .with_film(SurrogateFilm::from_config(cfg));
    // over every speed of the map: a profile run moves through them
    if law.max_gap_datum_m() >= cfg.gear.backlash_m {
        return Err(CaseError::OnsetFilmExceedsBacklash {
            film_m: law.max_gap_datum_m(),
            onset_n: cfg.dynamics.contact_onset_force_n,
            backlash_m: cfg.gear.backlash_m,
        });
    }
    Ok(law)
}

/// Run the case of `cfg` (model, crack, speed, torque and window from the config) with the
/// contact map `map` where the model needs one.
pub fn simulate(
    cfg: &Config,
    map: Option<&ContactMap>,
    progress: impl FnMut(u64, u64),
) -> Result<Simulation, CaseError> {
    simulate_with(cfg, map, None, progress)
}

/// [`simulate`] under an operating profile (`dynamics::profile`): speed and torque from the
/// profile instead of the config's operating point, the whole profile recorded with
/// [`profile_settings`]. The config's speed and torque set only the linearisation reported
/// with the run.
pub fn simulate_profile(
    cfg: &Config,
    map: Option<&ContactMap>,
    profile: Arc<Profile>,
    progress: impl FnMut(u64, u64),
) -> Result<Simulation, CaseError> {
    simulate_with(cfg, map, Some(profile), progress)
}

fn simulate_with(
    cfg: &Config,
    map: Option<&ContactMap>,
    profile: Option<Arc<Profile>>,
    progress: impl FnMut(u64, u64),
) -> Result<Simulation, CaseError> {
    simulate_in(&CaseCache::new(map), cfg, profile, progress)
}

/// [`simulate`] (`profile`: [`simulate_profile`]) over the map of `cache`, with the structure
/// and the map laws from `cache`: the same numbers, bit for bit, without rebuilding what the
/// cases of a study share ([`CaseCache`]).
pub fn simulate_in(
    cache: &CaseCache,
    cfg: &Config,
    profile: Option<Arc<Profile>>,
    progress: impl FnMut(u64, u64),
) -> Result<Simulation, CaseError> {
    // a profile run starts at the profile's first speed (the map law is built there)
    let at_start = super::profile::start_config(cfg, profile.as_deref());
    let cfg: &Config = &at_start;
    let model = cfg.simulation.model;
    let mut cs = CaseSetup::new_in(cache, cfg)?;
    if let Some(p) = &profile {
        cs.settings = profile_settings(cfg, p);
    }
    let profile = profile.as_ref();
    // two pair-law types: a linear tabulated stiffness (hertz, traditional) and the map law
    // (tdc, ddc); each runs the same monomorphised time loop
    let (record, wall_s) = match model_law(cache, cfg, &cs)? {
        ModelLaw::Table(law) => integrate(cfg, &cs, profile, law, progress)?,
        ModelLaw::Map(mut law) => {
            if profile.is_none() {
                // the whole run at one speed: the speed blends of the map and of the force
                // laws once, not at every step (bit-identical)
                law.freeze_speed();
            }
            integrate(cfg, &cs, profile, *law, progress)?
        }
    };
    let k_model_mean_n_per_m = static_mesh_stiffness_in(cache, cfg, model)?.mean_n_per_m;
    Ok(Simulation {
        record,
        settings: cs.settings,
        k_mean_n_per_m: cs.k_mean_n_per_m,
        k_model_mean_n_per_m,
        plant: cs.plant,
        wall_s,
    })
}

/// The mesh stiffness the equations of motion of `model` linearise about: k_m of the model's
/// pair law at the static tooth force T_p / r_bp over one mesh period of the healthy pair
/// ([`super::linearise::mesh_stiffness_at_load`], eqs. 10-13), with
/// `cfg.stiffness.samples_per_mesh` samples. The laws are those [`simulate`] runs: the map law
/// (TDC, DDC), the traditional table fixed at the static load, the constant Hertz contact.
/// `map` is needed except for `hertz`; `cfg.crack` and `cfg.simulation.model` are ignored.
pub fn static_mesh_stiffness(
    cfg: &Config,
    model: ContactModel,
    map: Option<&ContactMap>,
) -> Result<super::linearise::StaticMeshStiffness, CaseError> {
    static_mesh_stiffness_in(&CaseCache::new(map), cfg, model)
}

/// [`static_mesh_stiffness`] over the map of `cache`, with its structures and laws.
pub fn static_mesh_stiffness_in(
    cache: &CaseCache,
    cfg: &Config,
    model: ContactModel,
) -> Result<super::linearise::StaticMeshStiffness, CaseError> {
    use super::linearise::mesh_stiffness_at_load;
    let mut healthy = cfg.clone();
    healthy.crack.severity = 0.0;
    let cs = CaseSetup::new_in(cache, &healthy)?;
    let f_static = cfg.operating.pinion_torque_n_m / cs.pair.pinion.base_m;
    let samples = cfg.stiffness.samples_per_mesh;
    // the law of `model` (the case set-up above is the config's)
    healthy.simulation.model = model;
    match model_law(cache, &healthy, &cs)? {
        ModelLaw::Table(law) => Ok(mesh_stiffness_at_load(&cs.pair, &law, f_static, samples)?),
        ModelLaw::Map(law) => Ok(mesh_stiffness_at_load(&cs.pair, &*law, f_static, samples)?),
    }
}
