//! A packing as the retention model sees it: its candidate pairs (r, R2, D*, which grains, the
//! contact normal), its grains' and sample's volumes, the liquid and solid constants, and one
//! point of a retention curve. Both curve paths ([`crate::retention`], [`crate::fast`]) stand on
//! it, neither on the other.

use packing::{ContactList, Packing};
use tablegen::table::Table;
use tablegen::units::OrderedPair;

/// Grain density used when none is given (quartz, kg/m^3): one definition for `evaluator
/// curve` and `evaluator study`.
pub const DEFAULT_GRAIN_DENSITY: f64 = 2650.0;
/// Water density, kg/m^3.
pub const DEFAULT_WATER_DENSITY: f64 = 1000.0;

/// The liquid and the grains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Contact angle, degrees.
    pub theta_deg: f64,
    /// Surface tension, N/m.
    pub surface_tension: f64,
    /// Grain density, kg/m^3.
    pub grain_density: f64,
    /// Water density, kg/m^3.
    pub water_density: f64,
}

/// Which branch of the retention curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WaterPath {
    /// Bridges wherever D/R2 <= D*_rupt (the drying path from a wet state).
    Drying,
    /// Bridges only at contacts: D/R2 <= `tolerance` (after the overlap rule D = 0).
    Wetting {
        /// Largest D/R2 counted as a contact.
        tolerance: f64,
    },
}

/// One candidate pair: what the bridge depends on, and its geometry when positions are known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairGeom {
    /// r = min/max radius.
    pub r: f64,
    /// R2, metres.
    pub r2: f64,
    /// D/R2 (0 for overlapping grains).
    pub dstar: f64,
    /// Index of the smaller grain (its filling angle is delta1) and of the larger.
    pub grains: (usize, usize),
    /// Unit vector from the smaller grain to the larger, and the branch vector (metres).
    pub geometry: Option<([f64; 3], [f64; 3])>,
}

impl PairGeom {
    /// The pair of grains `i, j` with radii `radii` (m, either order) and surface gap `gap` (m,
    /// negative where they overlap: D* = 0 there), and the contact normal from grain `i` to `j`
    /// with the branch vector when positions are known: ordered so that sphere 1 is the
    /// smaller ([`OrderedPair`]), the normal flipped with it.
    pub fn new(
        grains: (usize, usize),
        radii: (f64, f64),
        gap: f64,
        geometry: Option<([f64; 3], [f64; 3])>,
    ) -> Self {
        let o = OrderedPair::of(radii.0, radii.1);
        let grains = if o.swapped { (grains.1, grains.0) } else { grains };
        let geometry = geometry.map(|(n, l)| if o.swapped { (n.map(|x| -x), l) } else { (n, l) });
        PairGeom { r: o.r, r2: o.r2, dstar: gap.max(0.0) / o.r2, grains, geometry }
    }
}

/// A packing reduced to what the retention curve needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Candidate pairs.
    pub pairs: Vec<PairGeom>,
    /// Number of grains.
    pub grains: usize,
    /// Cell (or box) volume, m^3.
    pub cell_volume: f64,
    /// Volume of the grains, m^3.
    pub grains_volume: f64,
    /// Where `cell_volume` came from (every output says it).
    pub volume_source: VolumeSource,
}

/// How the sample's total volume (grains and voids) is known: the saturation needs the void
/// volume, which a packing without a periodic cell or box does not give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleVolume {
    /// The packing file's periodic cell or box (an error when it has neither).
    FromFile,
    /// Stated, m^3.
    Given(f64),
    /// From a measured porosity n: V = V_grains / (1 - n).
    Porosity(f64),
    /// The grains' axis-aligned bounding box (centres +- radii): walls touching the outer grains.
    GrainsBox,
}

/// Where a scene's total volume came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeSource {
    /// The packing's periodic cell.
    PeriodicCell,
    /// The packing file's (non-periodic) box.
    FileBox,
    /// Stated by the caller ([`SampleVolume::Given`]).
    Given,
    /// From a stated porosity ([`SampleVolume::Porosity`]).
    Porosity,
    /// The grains' bounding box ([`SampleVolume::GrainsBox`]).
    GrainsBox,
    /// The header of a contact list.
    ContactList,
}

impl VolumeSource {
    /// The name used in outputs (`sample_volume_source`).
    pub fn name(self) -> &'static str {
        match self {
            VolumeSource::PeriodicCell => "periodic cell",
            VolumeSource::FileBox => "box of the packing file",
            VolumeSource::Given => "stated volume",
            VolumeSource::Porosity => "stated porosity",
            VolumeSource::GrainsBox => "bounding box of the grains",
            VolumeSource::ContactList => "contact list header",
        }
    }
}

impl SampleVolume {
    /// The total volume of packing `p` (m^3) and where it came from.
    ///
    /// # Errors
    /// A packing without a cell or box under [`SampleVolume::FromFile`]; a stated volume that is
    /// not finite and > 0, or a porosity outside (0, 1).
    pub fn of(self, p: &Packing) -> Result<(f64, VolumeSource), String> {
        match self {
            SampleVolume::FromFile => {
                let v = p.volume().map_err(|_| {
                    "the packing has no periodic cell or box: its void volume is unknown (state \
                     it: --sample-volume, --porosity or --grains-box)"
                        .to_string()
                })?;
                let src = match p.domain() {
                    packing::Domain::Periodic(_) => VolumeSource::PeriodicCell,
                    _ => VolumeSource::FileBox,
                };
                Ok((v, src))
            }
            SampleVolume::Given(v) if v > 0.0 && v.is_finite() => Ok((v, VolumeSource::Given)),
            SampleVolume::Given(v) => {
                Err(format!("sample volume {v:e} m3: must be finite and > 0"))
            }
            SampleVolume::Porosity(n) if n > 0.0 && n < 1.0 => {
                Ok((p.grains_volume() / (1.0 - n), VolumeSource::Porosity))
            }
            SampleVolume::Porosity(n) => Err(format!("porosity {n}: must be in (0, 1)")),
            SampleVolume::GrainsBox => {
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for s in p.spheres() {
                    for k in 0..3 {
                        lo[k] = lo[k].min(s.pos[k] - s.radius);
                        hi[k] = hi[k].max(s.pos[k] + s.radius);
                    }
                }
                let v = (0..3).map(|k| hi[k] - lo[k]).product::<f64>();
                if v > 0.0 && v.is_finite() {
                    Ok((v, VolumeSource::GrainsBox))
                } else {
                    Err("the grains' bounding box has no volume".into())
                }
            }
        }
    }
}

/// One point of a retention curve (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Suction, Pa.
    pub suction_pa: f64,
    /// Number of bridges.
    pub bridges: usize,
    /// Capillary coordination number: bridges per grain with each bridge counted at both of
    /// its grains (2 bridges / grains), as soil and DEM people count contacts.
    pub coordination_number: f64,
    /// Water volume, m^3.
    pub water_volume: f64,
    /// Degree of saturation Vw / Vv.
    pub saturation: f64,
    /// Vw / Vcell.
    pub water_content_volumetric: f64,
    /// rho_w Vw / (rho_s Vs).
    pub water_content_gravimetric: f64,
    /// Fraction of grains with two bridges whose menisci overlap (None without positions).
    pub merged_fraction: Option<f64>,
    /// (1/Vcell) sum F n (x) l, Pa (None without positions). Attractive forces count positive.
    pub stress: Option<[[f64; 3]; 3]>,
    /// Mean of the stress tensor, Pa.
    pub capillary_stress_mean: Option<f64>,
    /// Deviatoric invariant sqrt(3/2 s:s) of the stress tensor, Pa.
    pub capillary_stress_deviator: Option<f64>,
    /// Pairs answered by the exact solver because the table did not cover them.
    pub exact_fallback_pairs: usize,
}

impl Point {
    /// A point with no water and no bridges (every count and value zero, no stress or merged
    /// fraction): the start of a struct update.
    pub fn empty() -> Point {
        Point {
            suction_pa: 0.0,
            bridges: 0,
            coordination_number: 0.0,
            water_volume: 0.0,
            saturation: 0.0,
            water_content_volumetric: 0.0,
            water_content_gravimetric: 0.0,
            merged_fraction: None,
            stress: None,
            capillary_stress_mean: None,
            capillary_stress_deviator: None,
            exact_fallback_pairs: 0,
        }
    }

    /// The first field that is not finite (NaN or infinite), if any: a curve must never print
    /// one as a number.
    pub fn non_finite(&self) -> Option<&'static str> {
        let mut fields = vec![
            ("coordination_number", self.coordination_number),
            ("water_volume", self.water_volume),
            ("saturation", self.saturation),
            ("water_content_volumetric", self.water_content_volumetric),
            ("water_content_gravimetric", self.water_content_gravimetric),
        ];
        fields.extend(self.merged_fraction.map(|x| ("merged_fraction", x)));
        fields.extend(self.capillary_stress_mean.map(|x| ("capillary_stress_mean", x)));
        fields.extend(self.capillary_stress_deviator.map(|x| ("capillary_stress_deviator", x)));
        if let Some(st) = self.stress {
            fields.extend(st.iter().flatten().map(|x| ("stress", *x)));
        }
        fields.into_iter().find(|(_, x)| !x.is_finite()).map(|(n, _)| n)
    }
}

impl Scene {
    /// The candidate pairs of a packing whose gap may hold a bridge at some suction of
    /// `suctions_pa`: D <= `reach(R1, R2)`.
    ///
    /// # Errors
    /// When the sample's volume is unknown ([`SampleVolume::of`]) or the pair search fails.
    pub fn from_packing(
        p: &Packing,
        sample: SampleVolume,
        reach: impl Fn(f64, f64) -> f64,
        max_reach: f64,
    ) -> Result<Scene, String> {
        let (cell_volume, volume_source) = sample.of(p)?;
        // Porosity 1 - grains / cell must be > 0: no void would give a negative or infinite
        // saturation.
        let grains_volume = p.grains_volume();
        if !(grains_volume < cell_volume) {
            return Err(format!(
                "the grains' volume {grains_volume:.6e} m3 is not less than the cell's volume \
                 {cell_volume:.6e} m3 ({}; porosity {:.4}): check the length unit and the cell",
                volume_source.name(),
                1.0 - grains_volume / cell_volume
            ));
        }
        let pairs = packing::pairs(p, reach, max_reach).map_err(|e| e.to_string())?;
        // Two centres closer than 1e-9 of the smaller radius (the bit-exact duplicate check of
        // the readers misses those that coincide only after periodic wrapping): the same grain
        // twice, with no contact normal.
        if let Some(q) = pairs.iter().find(|q| !(q.distance > 1e-9 * q.r1.min(q.r2))) {
            return Err(format!(
                "grains {} and {} (0-based, in file order) have centres {:e} m apart (after \
                 periodic wrapping): the same grain twice",
                q.i, q.j, q.distance
            ));
        }
        let out = pairs
            .iter()
            .map(|q| PairGeom::new((q.i, q.j), (q.r1, q.r2), q.gap, Some((q.normal, q.branch))))
            .collect();
        Ok(Scene {
            pairs: out,
            grains: p.spheres().len(),
            cell_volume,
            grains_volume,
            volume_source,
        })
    }

    /// The candidate pairs of a packing for a drying curve from suction `s_min` (Pa) up, or
    /// for a wetting curve (contacts within `wetting_tolerance` R2), with the reach of
    /// [`tablegen::table::bridge_reach`].
    ///
    /// # Errors
    /// As [`Scene::from_packing`].
    pub fn for_curve(
        p: &Packing,
        sample: SampleVolume,
        m: &Material,
        table: Option<&Table>,
        s_min: f64,
        path: WaterPath,
    ) -> Result<Scene, String> {
        use tablegen::table::{bridge_reach, max_bridge_reach};
        let st = p.radius_stats();
        let (th, sg) = (m.theta_deg, m.surface_tension);
        match path {
            WaterPath::Wetting { tolerance } => {
                Scene::from_packing(p, sample, |a, b| tolerance * a.max(b), tolerance * st.max)
            }
            WaterPath::Drying => Scene::from_packing(
                p,
                sample,
                |a, b| bridge_reach(table, th, sg, s_min, a, b),
                max_bridge_reach(table, th, sg, s_min, st.min, st.max),
            ),
        }
    }

    /// The pairs of an explicit contact list (no positions: no stress or merged fraction).
    pub fn from_contacts(c: &ContactList) -> Scene {
        let pairs = c
            .contacts()
            .iter()
            .map(|q| PairGeom::new((q.i, q.j), (q.r1, q.r2), q.gap, None))
            .collect();
        Scene {
            pairs,
            grains: c.grains(),
            cell_volume: c.cell_volume(),
            grains_volume: c.grains_volume(),
            volume_source: VolumeSource::ContactList,
        }
    }
}

/// Mean stress and deviatoric magnitude sqrt(3/2 s:s) of a stress tensor (one definition for
/// both curve paths).
pub(crate) fn mean_and_deviator(st: &[[f64; 3]; 3]) -> (f64, f64) {
    let mean = (st[0][0] + st[1][1] + st[2][2]) / 3.0;
    let mut j2 = 0.0;
    for (a, row) in st.iter().enumerate() {
        for (b, x) in row.iter().enumerate() {
            let d = x - if a == b { mean } else { 0.0 };
            j2 += d * d;
        }
    }
    (mean, (1.5 * j2).sqrt())
}
