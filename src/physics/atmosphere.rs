//! Atmosphere (model §4): the SKYAERO two-layer model, the U.S. Standard Atmosphere 1976, and the
//! default "extended" model that keeps SKYAERO's site-adapted lower atmosphere and continues it
//! with the 1976 standard's layers so that 100–500 km apogees are meaningful.
//!
//! Everything is in English units (ft, °R, lbf/ft², slug/ft³, ft/s); altitudes are geometric MSL.
//!
//! # The three models
//!
//! * [`AtmosphereModel::TwoLayer`]: exactly SKYAERO's troposphere (lapse α through the measured
//!   launch temperature) and isothermal stratosphere at every altitude, for cross-checks against
//!   VBA runs.
//! * [`AtmosphereModel::Us76`]: the U.S. Standard Atmosphere 1976 (seven geopotential layers to
//!   86 km geometric, its tabulated upper atmosphere to 1000 km). The site inputs are ignored.
//! * [`AtmosphereModel::Extended`] (default): the two-layer model up to the top of the standard's
//!   isothermal layer (20 km geopotential = 65,823.9 ft geometric), then the standard's lapse
//!   rates with the two-layer tropopause temperature offset carried upward and pressure integrated
//!   hydrostatically from the two-layer pressure at the junction; above 86 km the standard's
//!   tabulated pressure and density are scaled by constant ratios that make them continuous at
//!   86 km.
//!
//! # Gas properties and temperatures
//!
//! The two-layer and extended models use SKYAERO's R = 1716 ft·lbf/(slug·°R) and γ = 1.405
//! everywhere, so density and speed of sound stay continuous at the 20 km junction; US76 uses the
//! standard's R = R*/M0 = 287.053 J/(kg·K) (1716.563 ft·lbf/(slug·°R)) and γ = 1.4. Below 86 km
//! density and speed of sound use the standard's molecular-scale temperature, while the reported
//! temperature is kinetic (molecular-scale × the standard's M/M0, which differs from 1 only between
//! 80 and 86 km), so temperature is continuous with the upper atmosphere at 86 km.
//!
//! # Junctions (geometric ft)
//!
//! Two-layer: the tropopause h_T (39,190.868 ft at 34°). Extended: h_T; 65,823.9 (20 km
//! geopotential); 105,518.1 (32 km); 155,348.1 (47 km); 168,676.1 (51 km); 235,570.8 (71 km);
//! 282,152.1 (84.852 km); 282,152.2 (86 km geometric, table hand-over); the upper temperature
//! segments at 298,556.4 (91 km), 360,892.4 (110 km) and 393,700.8 (120 km). US76: the same
//! plus 36,151.8 (11 km geopotential), with sea level as the first layer base instead of h_T.
//!
//! # Above 86 km
//!
//! Pressure and density come from the standard's tabulated values (U.S. Standard Atmosphere 1976,
//! Table I, geometric altitude) at 25 knots between 86 and 1000 km, interpolated by a cubic
//! Hermite in ln p and ln ρ. Log-linear interpolation between knots this far apart is off by up to
//! 5 % (the log curves bend where the temperature rises); the Hermite, fed with slopes from the
//! standard's own hydrostatic equation, stays within 0.3 % of the standard's printed values between
//! knots, at the cost of a few multiply-adds. Above 1000 km ln p and ln ρ continue linearly with
//! their 1000 km slopes; temperature follows the standard's exponential law toward T∞ = 1000 K.

use super::power_table::PowerTable;

/// Standard gravity g_s, ft/s²: converts weight to mass and drives the hydrostatic equation
/// (model §4, manual Figure 2).
pub const STANDARD_GRAVITY_FPS2: f64 = 32.174;
/// Sea-level pressure p0, lbf/ft² (model §4, manual Figure 2).
pub const SEA_LEVEL_PRESSURE_PSF: f64 = 2116.229;
/// Specific gas constant of air R, ft·lbf/(slug·°R) (model §4, manual Figure 2).
pub const GAS_CONSTANT_FT_LBF_PER_SLUG_R: f64 = 1716.0;
/// Heat capacity ratio γ of moist air used by SKYAERO for the speed of sound (model §4).
pub const HEAT_CAPACITY_RATIO: f64 = 1.405;
/// Tropospheric lapse rate α, °R/ft (model §4; the manual shows it rounded to −0.0036).
pub const LAPSE_RATE_R_PER_FT: f64 = -0.003_566_2;
/// Equatorial tropopause altitude, ft: goes with cos φ in the tropopause formula (model §4).
pub const EQUATORIAL_TROPOPAUSE_FT: f64 = 52_500.0;
/// Polar tropopause altitude, ft: goes with sin φ in the tropopause formula (model §4).
pub const POLAR_TROPOPAUSE_FT: f64 = 27_900.0;

/// Offset from °F to °R (model §4).
const FAHRENHEIT_TO_RANKINE: f64 = 459.67;
/// Exact definitions of the foot, the pound-force and the kelvin-to-rankine ratio.
const M_PER_FT: f64 = 0.3048;
const N_PER_LBF: f64 = 4.448_221_615_260_5;
const RANKINE_PER_KELVIN: f64 = 1.8;
const PA_PER_PSF: f64 = N_PER_LBF / (M_PER_FT * M_PER_FT);

/// U.S. Standard Atmosphere 1976 defining constants.
const US76_SEA_LEVEL_TEMPERATURE_K: f64 = 288.15;
const US76_SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;
const US76_G0_MPS2: f64 = 9.806_65;
const US76_UNIVERSAL_GAS_CONSTANT: f64 = 8_314.32;
const US76_SEA_LEVEL_MOLECULAR_WEIGHT: f64 = 28.964_4;
const US76_EARTH_RADIUS_M: f64 = 6_356_766.0;
const US76_HEAT_CAPACITY_RATIO: f64 = 1.4;
/// The standard's layers below 86 km: (base geopotential altitude km, lapse rate K/km).
const US76_LAYERS: [(f64, f64); 8] = [
    (0.0, -6.5),
    (11.0, 0.0),
    (20.0, 1.0),
    (32.0, 2.8),
    (47.0, 0.0),
    (51.0, -2.8),
    (71.0, -2.0),
    (84.852, 0.0),
];
/// Index in [`US76_LAYERS`] of the layer that starts at the top of the isothermal layer (20 km),
/// where the extended model leaves the two-layer model.
const US76_JUNCTION_LAYER: usize = 2;
const MAX_LAYERS: usize = US76_LAYERS.len();

/// Geometric altitude where the layered lower atmosphere hands over to the table, km and ft.
const UPPER_BASE_KM: f64 = 86.0;
const UPPER_BASE_FT: f64 = UPPER_BASE_KM * 1000.0 / M_PER_FT;

/// The standard's ratio M/M0 of mean molecular weight between 80 and 86 km (Table 8), every
/// 0.5 km: kinetic temperature = molecular-scale temperature × M/M0, which makes the kinetic
/// temperature continuous with the upper atmosphere's 186.8673 K at 86 km.
const MOLECULAR_WEIGHT_RATIO_START_KM: f64 = 80.0;
const MOLECULAR_WEIGHT_RATIO_STEP_KM: f64 = 0.5;
const MOLECULAR_WEIGHT_RATIO: [f64; 13] = [
    1.000_000, 0.999_996, 0.999_989, 0.999_971, 0.999_941, 0.999_909, 0.999_870, 0.999_829,
    0.999_786, 0.999_741, 0.999_694, 0.999_641, 0.999_579,
];

/// The standard's kinetic temperature above 86 km (Table 5 and eqs. 25–31, geometric km, K).
const T_ISOTHERMAL_K: f64 = 186.867_3;
const Z_ELLIPSE_START_KM: f64 = 91.0;
const T_ELLIPSE_CENTRE_K: f64 = 263.190_5;
const ELLIPSE_A_K: f64 = -76.323_2;
const ELLIPSE_HALF_WIDTH_KM: f64 = 19.942_9;
const Z_LINEAR_START_KM: f64 = 110.0;
const T_LINEAR_START_K: f64 = 240.0;
const LINEAR_LAPSE_K_PER_KM: f64 = 12.0;
const Z_EXPONENTIAL_START_KM: f64 = 120.0;
const T_EXPONENTIAL_START_K: f64 = 360.0;
const EXPONENTIAL_LAMBDA_PER_KM: f64 = 0.018_75;
const T_INFINITY_K: f64 = 1000.0;
const US76_EARTH_RADIUS_KM: f64 = US76_EARTH_RADIUS_M / 1000.0;

/// One knot of the upper-atmosphere table: the standard's pressure and density, and the slopes of
/// their logarithms. The slopes were derived from the standard's hydrostatic equation,
/// d ln p/dz = −g(z)·M(z)/(R*·T(z)) and d ln ρ/dz = d ln p/dz + d ln M/dz − d ln T/dz, with its
/// tabulated mean molecular weight M(z) and its defined kinetic temperature T(z).
#[derive(Debug, Clone, Copy, PartialEq)]
struct UpperKnot {
    altitude_km: f64,
    pressure_pa: f64,
    density_kg_m3: f64,
    ln_pressure_slope_per_km: f64,
    ln_density_slope_per_km: f64,
}

const fn knot(
    altitude_km: f64,
    pressure_pa: f64,
    density_kg_m3: f64,
    dp: f64,
    dr: f64,
) -> UpperKnot {
    UpperKnot {
        altitude_km,
        pressure_pa,
        density_kg_m3,
        ln_pressure_slope_per_km: dp,
        ln_density_slope_per_km: dr,
    }
}

/// U.S. Standard Atmosphere 1976, Table I (geometric altitude), 86–1000 km, to the standard's
/// printed precision: altitude km, pressure Pa, density kg/m³, d ln p/dz and d ln ρ/dz per km.
const UPPER_TABLE: [UpperKnot; 25] = [
    knot(86.0, 3.7338e-1, 6.958e-6, -0.177_884, -0.177_930),
    knot(93.0, 1.0801e-1, 1.999e-6, -0.176_338, -0.179_682),
    knot(100.0, 3.2011e-2, 5.604e-7, -0.166_433, -0.179_396),
    knot(107.0, 1.0752e-2, 1.643e-7, -0.144_882, -0.172_971),
    knot(114.0, 4.4474e-3, 4.975e-8, -0.105_885, -0.151_700),
    knot(121.0, 2.3401e-3, 1.977e-8, -0.079_777, -0.114_643),
    knot(128.0, 1.4183e-3, 9.717e-9, -0.064_564, -0.090_341),
    knot(135.0, 9.3569e-4, 5.465e-9, -0.054_928, -0.075_111),
    knot(142.0, 6.5294e-4, 3.358e-9, -0.048_258, -0.064_675),
    knot(150.0, 4.5422e-4, 2.076e-9, -0.042_766, -0.056_092),
    knot(160.0, 3.0394e-4, 1.233e-9, -0.037_861, -0.048_485),
    knot(170.0, 2.1210e-4, 7.815e-10, -0.034_273, -0.043_029),
    knot(180.0, 1.5272e-4, 5.194e-10, -0.031_540, -0.038_862),
    knot(190.0, 1.1265e-4, 3.581e-10, -0.029_387, -0.035_655),
    knot(200.0, 8.4736e-5, 2.541e-10, -0.027_633, -0.033_078),
    knot(220.0, 5.0150e-5, 1.367e-10, -0.024_967, -0.029_145),
    knot(260.0, 1.9894e-5, 4.742e-11, -0.021_578, -0.024_237),
    knot(300.0, 8.7704e-6, 1.916e-11, -0.019_539, -0.021_318),
    knot(400.0, 1.4518e-6, 2.803e-12, -0.016_753, -0.017_713),
    knot(500.0, 3.0236e-7, 5.215e-13, -0.014_538, -0.016_047),
    knot(600.0, 8.2130e-8, 1.137e-13, -0.011_337, -0.014_305),
    knot(700.0, 3.1908e-8, 3.070e-14, -0.007_657, -0.011_646),
    knot(800.0, 1.7036e-8, 1.136e-14, -0.005_155, -0.008_282),
    knot(900.0, 1.0873e-8, 5.759e-15, -0.003_982, -0.005_529),
    knot(1000.0, 7.5138e-9, 3.561e-15, -0.003_470, -0.004_349),
];
const UPPER_KNOTS: usize = UPPER_TABLE.len();

pub use crate::deck::AtmosphereModel;

/// Inputs that define the SKYAERO adaptation (model §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereSite {
    /// Launch-site surface temperature, °F (measured ~6 ft AGL; SKYAERO uses it at site altitude).
    pub launch_temperature_f: f64,
    /// Launch-site altitude, ft MSL.
    pub site_altitude_ft: f64,
    /// Geodetic latitude of the site, degrees: sets the tropopause altitude.
    pub latitude_deg: f64,
}

/// State of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Kinetic temperature, °R.
    pub temperature_r: f64,
    /// Static pressure, lbf/ft².
    pub pressure_psf: f64,
    /// Mass density, slug/ft³.
    pub density_slug_ft3: f64,
    /// Speed of sound √(γ·R·T), ft/s (nominal above 86 km, see [`Atmosphere::at`]).
    pub speed_of_sound_fps: f64,
}

/// An atmosphere model with its per-run constants precomputed, so [`Atmosphere::at`] costs a small
/// search, one `powf` or `exp` (two `exp` above 86 km) and a square root.
#[derive(Debug, Clone, PartialEq)]
pub struct Atmosphere {
    model: AtmosphereModel,
    gas: Gas,
    /// SKYAERO troposphere and stratosphere in geometric ft: the white cells, and the atmosphere of
    /// the two-layer model and of the extended model below the junction.
    two_layer: LayerStack,
    /// Geometric altitude of the 20 km geopotential junction, ft.
    junction_ft: f64,
    /// The standard's layers below 86 km in geopotential ft: from sea level for US76, from the
    /// junction (with the temperature offset) for the extended and two-layer models.
    layered: LayerStack,
    /// Model temperature minus the standard's temperature above the junction, °R (0 for US76).
    temperature_offset_r: f64,
    upper: UpperAtmosphere,
    /// The troposphere by table instead of `powf` (the dispersion fast path only).
    troposphere_table: Option<TabulatedTroposphere>,
    /// Geometric altitudes where the temperature profile has a corner, ascending, and how many.
    corners: ([f64; MAX_CORNERS], usize),
}

/// At most: the tropopause, the junction, the standard's bases and 86 km.
const MAX_CORNERS: usize = MAX_LAYERS + 3;

/// The troposphere's base state and the table of its powers (see `power_table`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TabulatedTroposphere {
    table: &'static PowerTable,
    inv_base_temperature_r: f64,
    base_pressure_psf: f64,
    base_density_slug_ft3: f64,
    base_speed_of_sound_fps: f64,
}

/// SKYAERO's troposphere powers x^e, x^(e−1), x^½ (e = −g_s/(R·α)) tabulated once for every
/// run, for x = T/T0 in [0.5, 1.05]: T0 from 400 to 650 °R covers the tropopause (x ≥ 0.53)
/// and sites below sea level; outside the table the exact formulas are used.
fn troposphere_table() -> &'static PowerTable {
    static TABLE: std::sync::OnceLock<PowerTable> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let g_over_r = STANDARD_GRAVITY_FPS2 / GAS_CONSTANT_FT_LBF_PER_SLUG_R;
        let e = -g_over_r / LAPSE_RATE_R_PER_FT;
        PowerTable::new([e, e - 1.0, 0.5], 0.5, 1.05, 2048)
    })
}

impl Atmosphere {
    /// Precompute a model for a launch site. The site is ignored by [`AtmosphereModel::Us76`]
    /// except for the white-cell getters, which always report the SKYAERO two-layer values.
    pub fn new(model: AtmosphereModel, site: AtmosphereSite) -> Self {
        let two_layer = two_layer_stack(site);
        let junction_ft =
            geometric_from_geopotential_ft(km_to_ft(US76_LAYERS[US76_JUNCTION_LAYER].0));
        let (gas, layered, temperature_offset_r) = match model {
            AtmosphereModel::Us76 => (Gas::US76, us76_stack(), 0.0),
            AtmosphereModel::Extended | AtmosphereModel::TwoLayer => {
                let (temperature_r, pressure_psf) = two_layer.temperature_pressure(junction_ft);
                let layered = extended_stack(temperature_r, pressure_psf);
                (
                    Gas::SKYAERO,
                    layered,
                    temperature_r - us76_junction_temperature_r(),
                )
            }
        };
        let (t_molecular_r, pressure_psf) =
            layered.temperature_pressure(geopotential_from_geometric_ft(UPPER_BASE_FT));
        let density_slug_ft3 = gas.density_slug_ft3(pressure_psf, t_molecular_r);
        let corners = corners(model, &two_layer, junction_ft, &layered);
        Atmosphere {
            model,
            gas,
            two_layer,
            junction_ft,
            layered,
            temperature_offset_r,
            upper: UpperAtmosphere::matched_to(pressure_psf, density_slug_ft3),
            troposphere_table: None,
            corners,
        }
    }

    /// The geometric altitudes, ft, ascending, below and at 86 km where the temperature that
    /// sets the speed of sound has a corner (its lapse rate changes): the Mach number has a
    /// kink there, which the dispersion fast path ends its long coast steps on.
    pub fn corner_altitudes_ft(&self) -> &[f64] {
        &self.corners.0[..self.corners.1]
    }

    /// Take the troposphere's power law from a table (see `power_table`): within 1e-12
    /// relative of [`Atmosphere::at`], without its `powf`. For the dispersion fast path; `run`
    /// never uses it.
    pub fn tabulate_troposphere(&mut self) {
        let table = troposphere_table();
        let l = self.two_layer.layers[0];
        let tabulable = matches!(
            l.law,
            PressureLaw::Power { exponent } if exponent == table.exponents()[0]
        );
        self.troposphere_table = tabulable.then(|| {
            let base = self.gas.state(
                l.base_temperature_r,
                l.base_temperature_r,
                l.base_pressure_psf,
            );
            TabulatedTroposphere {
                table,
                inv_base_temperature_r: 1.0 / l.base_temperature_r,
                base_pressure_psf: l.base_pressure_psf,
                base_density_slug_ft3: base.density_slug_ft3,
                base_speed_of_sound_fps: base.speed_of_sound_fps,
            }
        });
    }

    #[cfg(test)]
    /// True when the troposphere comes from the table ([`Atmosphere::tabulate_troposphere`]).
    pub fn is_tabulated(&self) -> bool {
        self.troposphere_table.is_some()
    }

    /// Air at a geometric altitude, ft MSL (model §4). Hot loop: called 4× per RK4 step.
    ///
    /// Below sea level the troposphere formulas extrapolate. Above 86 km the speed of sound is the
    /// nominal √(γ·R·T) with the kinetic temperature and sea-level gas properties: the standard does
    /// not define one there, and drag at those densities is negligible. This leaves a 0.02 % step
    /// in the speed of sound at 86 km (molecular-scale below, kinetic above); pressure, density
    /// and temperature are continuous there. NaN in gives NaN out; no input panics.
    pub fn at(&self, altitude_ft: f64) -> AirState {
        match self.model {
            AtmosphereModel::TwoLayer => self.two_layer_state(altitude_ft),
            AtmosphereModel::Extended if altitude_ft < self.junction_ft => {
                self.two_layer_state(altitude_ft)
            }
            AtmosphereModel::Extended | AtmosphereModel::Us76 => {
                if altitude_ft < UPPER_BASE_FT {
                    self.layered_state(altitude_ft)
                } else {
                    self.upper_state(altitude_ft)
                }
            }
        }
    }

    #[cfg(test)]
    /// The model this atmosphere evaluates.
    pub fn model(&self) -> AtmosphereModel {
        self.model
    }

    /// White cell "Sea Level Temperature, deg R": T0 = T_launch − α·h_site, the SKYAERO two-layer
    /// value whatever the model (model §4, ✔ 566.4386 °R).
    pub fn sea_level_temperature_r(&self) -> f64 {
        self.two_layer.layers[0].base_temperature_r
    }

    /// White cell "Sea Level Mass Density": p0/(R·T0), SKYAERO two-layer value whatever the model
    /// (model §4, ✔ 0.0022 slug/ft³).
    pub fn sea_level_density_slug_ft3(&self) -> f64 {
        Gas::SKYAERO.density_slug_ft3(SEA_LEVEL_PRESSURE_PSF, self.sea_level_temperature_r())
    }

    /// White cell "Tropopause Altitude": h_T = 1/√((cos φ/52,500)² + (sin φ/27,900)²) ft, SKYAERO
    /// two-layer value whatever the model (model §4, ✔ 39,190.868 ft at 34°).
    pub fn tropopause_altitude_ft(&self) -> f64 {
        self.two_layer.layers[1].base_ft
    }

    /// White cell "Tropopause Temperature": T_T = T0 + α·h_T, SKYAERO two-layer value whatever the
    /// model (model §4, ✔ 426.6762 °R).
    pub fn tropopause_temperature_r(&self) -> f64 {
        self.two_layer.layers[1].base_temperature_r
    }

    /// White cell "Tropopause Pressure": p_T = p0·(T_T/T0)^(−g_s/(R·α)), SKYAERO two-layer value
    /// whatever the model (model §4, ✔ 477.0892 lbf/ft²).
    pub fn tropopause_pressure_psf(&self) -> f64 {
        self.two_layer.layers[1].base_pressure_psf
    }

    /// SKYAERO's two layers, in geometric altitude with g_s (model §4).
    fn two_layer_state(&self, altitude_ft: f64) -> AirState {
        if let Some(tab) = &self.troposphere_table {
            let l = &self.two_layer.layers[0];
            if altitude_ft < self.two_layer.layers[1].base_ft {
                let temperature_r =
                    l.base_temperature_r + l.lapse_r_per_ft * (altitude_ft - l.base_ft);
                let x = temperature_r * tab.inv_base_temperature_r;
                if let Some([p, rho, a]) = tab.table.get(x) {
                    return AirState {
                        temperature_r,
                        pressure_psf: tab.base_pressure_psf * p,
                        density_slug_ft3: tab.base_density_slug_ft3 * rho,
                        speed_of_sound_fps: tab.base_speed_of_sound_fps * a,
                    };
                }
            }
        }
        let (temperature_r, pressure_psf) = self.two_layer.temperature_pressure(altitude_ft);
        self.gas.state(temperature_r, temperature_r, pressure_psf)
    }

    /// The standard's layers in geopotential altitude. Density and speed of sound use the
    /// molecular-scale temperature, as the standard does; the reported temperature is kinetic.
    fn layered_state(&self, altitude_ft: f64) -> AirState {
        let geopotential_ft = geopotential_from_geometric_ft(altitude_ft);
        let (t_molecular_r, pressure_psf) = self.layered.temperature_pressure(geopotential_ft);
        let ratio = molecular_weight_ratio(ft_to_km(altitude_ft));
        let t_kinetic_r =
            t_molecular_r - (1.0 - ratio) * (t_molecular_r - self.temperature_offset_r);
        self.gas.state(t_kinetic_r, t_molecular_r, pressure_psf)
    }

    /// Above 86 km: the standard's kinetic temperature plus the carried offset, and its tabulated
    /// pressure and density scaled to be continuous at 86 km.
    fn upper_state(&self, altitude_ft: f64) -> AirState {
        let altitude_km = ft_to_km(altitude_ft);
        let temperature_r =
            kinetic_temperature_k(altitude_km) * RANKINE_PER_KELVIN + self.temperature_offset_r;
        let (pressure_psf, density_slug_ft3) = self.upper.pressure_density(altitude_km);
        AirState {
            temperature_r,
            pressure_psf,
            density_slug_ft3,
            speed_of_sound_fps: self.gas.speed_of_sound_fps(temperature_r),
        }
    }
}

/// Gas properties for the equation of state and the speed of sound.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Gas {
    gas_constant: f64,
    heat_capacity_ratio: f64,
}

impl Gas {
    /// SKYAERO's moist air (model §4), also used above the junction by the extended model so that
    /// density and speed of sound stay continuous there.
    const SKYAERO: Gas = Gas {
        gas_constant: GAS_CONSTANT_FT_LBF_PER_SLUG_R,
        heat_capacity_ratio: HEAT_CAPACITY_RATIO,
    };
    /// The standard's dry air: R = R*/M0 = 287.053 J/(kg·K), γ = 1.4.
    const US76: Gas = Gas {
        gas_constant: US76_UNIVERSAL_GAS_CONSTANT
            / US76_SEA_LEVEL_MOLECULAR_WEIGHT
            / (M_PER_FT * M_PER_FT * RANKINE_PER_KELVIN),
        heat_capacity_ratio: US76_HEAT_CAPACITY_RATIO,
    };

    fn density_slug_ft3(&self, pressure_psf: f64, temperature_r: f64) -> f64 {
        pressure_psf / (self.gas_constant * temperature_r)
    }

    fn speed_of_sound_fps(&self, temperature_r: f64) -> f64 {
        (self.heat_capacity_ratio * self.gas_constant * temperature_r).sqrt()
    }

    /// Air state from the reported temperature, the temperature that enters ρ = p/(R·T) and
    /// a = √(γ·R·T), and the pressure.
    fn state(&self, temperature_r: f64, state_temperature_r: f64, pressure_psf: f64) -> AirState {
        AirState {
            temperature_r,
            pressure_psf,
            density_slug_ft3: self.density_slug_ft3(pressure_psf, state_temperature_r),
            speed_of_sound_fps: self.speed_of_sound_fps(state_temperature_r),
        }
    }
}

/// How pressure falls through a layer: a power law where the temperature has a gradient, an
/// exponential where the layer is isothermal.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PressureLaw {
    /// p = p_b·(T/T_b)^exponent, exponent = −g/(R·L).
    Power { exponent: f64 },
    /// p = p_b·exp(−k·Δh), k = g/(R·T_b).
    Exponential { inverse_scale_height_per_ft: f64 },
}

/// A layer of linear temperature in its altitude coordinate, with its base state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layer {
    base_ft: f64,
    base_temperature_r: f64,
    base_pressure_psf: f64,
    lapse_r_per_ft: f64,
    law: PressureLaw,
}

impl Layer {
    /// Placeholder for unused slots of a [`LayerStack`]; never evaluated.
    const UNUSED: Layer = Layer {
        base_ft: f64::INFINITY,
        base_temperature_r: 0.0,
        base_pressure_psf: 0.0,
        lapse_r_per_ft: 0.0,
        law: PressureLaw::Exponential {
            inverse_scale_height_per_ft: 0.0,
        },
    };

    /// A layer in hydrostatic equilibrium dp/dh = −ρ·g with ρ = p/(R·T), `g_over_r` = g/R.
    fn new(
        base_ft: f64,
        base_temperature_r: f64,
        base_pressure_psf: f64,
        lapse_r_per_ft: f64,
        g_over_r: f64,
    ) -> Self {
        let law = if lapse_r_per_ft == 0.0 {
            PressureLaw::Exponential {
                inverse_scale_height_per_ft: g_over_r / base_temperature_r,
            }
        } else {
            PressureLaw::Power {
                exponent: -g_over_r / lapse_r_per_ft,
            }
        };
        Layer {
            base_ft,
            base_temperature_r,
            base_pressure_psf,
            lapse_r_per_ft,
            law,
        }
    }

    /// Temperature (°R) and pressure (lbf/ft²) at `altitude_ft` in the layer's coordinate.
    fn temperature_pressure(&self, altitude_ft: f64) -> (f64, f64) {
        let dh = altitude_ft - self.base_ft;
        match self.law {
            PressureLaw::Power { exponent } => {
                let temperature_r = self.base_temperature_r + self.lapse_r_per_ft * dh;
                let pressure_psf = self.base_pressure_psf
                    * (temperature_r / self.base_temperature_r).powf(exponent);
                (temperature_r, pressure_psf)
            }
            PressureLaw::Exponential {
                inverse_scale_height_per_ft,
            } => (
                self.base_temperature_r,
                self.base_pressure_psf * (-inverse_scale_height_per_ft * dh).exp(),
            ),
        }
    }
}

/// Consecutive layers, each starting with the state at the top of the one below, so temperature
/// and pressure are continuous at every base by construction. The first layer extends downward,
/// the last upward.
#[derive(Debug, Clone, PartialEq)]
struct LayerStack {
    layers: [Layer; MAX_LAYERS],
    len: usize,
}

impl LayerStack {
    /// Build from (base altitude ft, lapse °R/ft) pairs and the state at the first base.
    fn build(
        profile: &[(f64, f64)],
        base_temperature_r: f64,
        base_pressure_psf: f64,
        g_over_r: f64,
    ) -> Self {
        let mut layers = [Layer::UNUSED; MAX_LAYERS];
        let (mut temperature_r, mut pressure_psf) = (base_temperature_r, base_pressure_psf);
        for (i, (slot, &(base_ft, lapse_r_per_ft))) in layers.iter_mut().zip(profile).enumerate() {
            *slot = Layer::new(
                base_ft,
                temperature_r,
                pressure_psf,
                lapse_r_per_ft,
                g_over_r,
            );
            if let Some(&(next_base_ft, _)) = profile.get(i + 1) {
                (temperature_r, pressure_psf) = slot.temperature_pressure(next_base_ft);
            }
        }
        LayerStack {
            layers,
            len: profile.len().min(MAX_LAYERS),
        }
    }

    /// Temperature and pressure at `altitude_ft` (in the stack's coordinate).
    fn temperature_pressure(&self, altitude_ft: f64) -> (f64, f64) {
        let layers = &self.layers[..self.len];
        let index = layers
            .partition_point(|layer| layer.base_ft <= altitude_ft)
            .saturating_sub(1);
        layers[index].temperature_pressure(altitude_ft)
    }
}

/// The corners of a model's temperature profile (see [`Atmosphere::corner_altitudes_ft`]): the
/// tropopause below the junction (two-layer and extended), the junction and the standard's
/// layer bases above it (extended; every base above the first for US76), and 86 km.
fn corners(
    model: AtmosphereModel,
    two_layer: &LayerStack,
    junction_ft: f64,
    layered: &LayerStack,
) -> ([f64; MAX_CORNERS], usize) {
    let mut out = ([0.0; MAX_CORNERS], 0);
    let mut push = |h: f64| {
        if out.1 < MAX_CORNERS && out.0[..out.1].last().is_none_or(|&l| h > l) {
            out.0[out.1] = h;
            out.1 += 1;
        }
    };
    let tropopause_ft = two_layer.layers[1].base_ft;
    match model {
        AtmosphereModel::TwoLayer => push(tropopause_ft),
        AtmosphereModel::Extended | AtmosphereModel::Us76 => {
            if model == AtmosphereModel::Extended {
                if tropopause_ft < junction_ft {
                    push(tropopause_ft);
                }
                push(junction_ft);
            }
            for layer in &layered.layers[1..layered.len] {
                let h = geometric_from_geopotential_ft(layer.base_ft);
                if h < UPPER_BASE_FT {
                    push(h);
                }
            }
            push(UPPER_BASE_FT);
        }
    }
    out
}

/// SKYAERO's troposphere through the launch temperature and isothermal stratosphere above the
/// latitude-dependent tropopause (model §4), in geometric ft with g_s.
fn two_layer_stack(site: AtmosphereSite) -> LayerStack {
    let launch_temperature_r = site.launch_temperature_f + FAHRENHEIT_TO_RANKINE;
    let sea_level_temperature_r =
        launch_temperature_r - LAPSE_RATE_R_PER_FT * site.site_altitude_ft;
    let profile = [
        (0.0, LAPSE_RATE_R_PER_FT),
        (tropopause_altitude_ft(site.latitude_deg), 0.0),
    ];
    let g_over_r = STANDARD_GRAVITY_FPS2 / GAS_CONSTANT_FT_LBF_PER_SLUG_R;
    LayerStack::build(
        &profile,
        sea_level_temperature_r,
        SEA_LEVEL_PRESSURE_PSF,
        g_over_r,
    )
}

/// Tropopause altitude from the Handbook of Geophysics ellipse (model §4): the equatorial 52,500 ft
/// goes with cos φ, the polar 27,900 ft with sin φ.
fn tropopause_altitude_ft(latitude_deg: f64) -> f64 {
    let phi = latitude_deg.to_radians();
    let c = phi.cos() / EQUATORIAL_TROPOPAUSE_FT;
    let s = phi.sin() / POLAR_TROPOPAUSE_FT;
    1.0 / (c * c + s * s).sqrt()
}

/// The standard's layer profile in English units: (base geopotential ft, lapse °R/ft).
fn us76_profile() -> [(f64, f64); MAX_LAYERS] {
    US76_LAYERS.map(|(base_km, lapse_k_per_km)| {
        (
            km_to_ft(base_km),
            lapse_k_per_km * RANKINE_PER_KELVIN / km_to_ft(1.0),
        )
    })
}

/// g0/R of the standard in English units.
fn us76_g_over_r() -> f64 {
    US76_G0_MPS2 / M_PER_FT / Gas::US76.gas_constant
}

/// The standard below 86 km, from its sea-level state.
fn us76_stack() -> LayerStack {
    LayerStack::build(
        &us76_profile(),
        US76_SEA_LEVEL_TEMPERATURE_K * RANKINE_PER_KELVIN,
        US76_SEA_LEVEL_PRESSURE_PA / PA_PER_PSF,
        us76_g_over_r(),
    )
}

/// The standard's temperature at the junction (216.65 K), °R.
fn us76_junction_temperature_r() -> f64 {
    us76_stack().layers[US76_JUNCTION_LAYER].base_temperature_r
}

/// The standard's layers above the junction, starting from the two-layer state there, with
/// SKYAERO's g_s and R so density is continuous at the junction.
fn extended_stack(junction_temperature_r: f64, junction_pressure_psf: f64) -> LayerStack {
    let g_over_r = STANDARD_GRAVITY_FPS2 / GAS_CONSTANT_FT_LBF_PER_SLUG_R;
    let profile = us76_profile();
    LayerStack::build(
        &profile[US76_JUNCTION_LAYER..],
        junction_temperature_r,
        junction_pressure_psf,
        g_over_r,
    )
}

/// The standard's tabulated upper atmosphere, its logarithms shifted by constants so pressure and
/// density equal the layered model's at 86 km. The ratios are held constant to 1000 km and beyond:
/// the shape (scale heights) is the standard's, the level is the model's. For US76 the shift only
/// converts units and removes the standard's own 1e-5 step between its two parts.
#[derive(Debug, Clone, PartialEq)]
struct UpperAtmosphere {
    ln_pressure_psf: [f64; UPPER_KNOTS],
    ln_density_slug_ft3: [f64; UPPER_KNOTS],
}

impl UpperAtmosphere {
    /// Scale the table to the layered model's pressure and density at 86 km.
    fn matched_to(pressure_psf_86km: f64, density_slug_ft3_86km: f64) -> Self {
        let base = UPPER_TABLE[0];
        let pressure_shift = pressure_psf_86km.ln() - base.pressure_pa.ln();
        let density_shift = density_slug_ft3_86km.ln() - base.density_kg_m3.ln();
        UpperAtmosphere {
            ln_pressure_psf: UPPER_TABLE.map(|k| k.pressure_pa.ln() + pressure_shift),
            ln_density_slug_ft3: UPPER_TABLE.map(|k| k.density_kg_m3.ln() + density_shift),
        }
    }

    /// Pressure (lbf/ft²) and density (slug/ft³) at a geometric altitude ≥ 86 km.
    fn pressure_density(&self, altitude_km: f64) -> (f64, f64) {
        let last = UPPER_KNOTS - 1;
        if altitude_km >= UPPER_TABLE[last].altitude_km {
            let dz = altitude_km - UPPER_TABLE[last].altitude_km;
            let ln_p = self.ln_pressure_psf[last] + UPPER_TABLE[last].ln_pressure_slope_per_km * dz;
            let ln_rho =
                self.ln_density_slug_ft3[last] + UPPER_TABLE[last].ln_density_slope_per_km * dz;
            return (ln_p.exp(), ln_rho.exp());
        }
        let i = UPPER_TABLE
            .partition_point(|k| k.altitude_km <= altitude_km)
            .saturating_sub(1)
            .min(last - 1);
        let (lo, hi) = (UPPER_TABLE[i], UPPER_TABLE[i + 1]);
        let h = hi.altitude_km - lo.altitude_km;
        let w = HermiteWeights::new((altitude_km - lo.altitude_km) / h);
        let ln_p = w.blend(
            self.ln_pressure_psf[i],
            self.ln_pressure_psf[i + 1],
            lo.ln_pressure_slope_per_km * h,
            hi.ln_pressure_slope_per_km * h,
        );
        let ln_rho = w.blend(
            self.ln_density_slug_ft3[i],
            self.ln_density_slug_ft3[i + 1],
            lo.ln_density_slope_per_km * h,
            hi.ln_density_slope_per_km * h,
        );
        (ln_p.exp(), ln_rho.exp())
    }
}

/// Cubic Hermite basis at a fraction t of an interval, shared by pressure and density.
struct HermiteWeights {
    value_lo: f64,
    value_hi: f64,
    slope_lo: f64,
    slope_hi: f64,
}

impl HermiteWeights {
    fn new(t: f64) -> Self {
        let t2 = t * t;
        let t3 = t2 * t;
        HermiteWeights {
            value_lo: 2.0 * t3 - 3.0 * t2 + 1.0,
            value_hi: -2.0 * t3 + 3.0 * t2,
            slope_lo: t3 - 2.0 * t2 + t,
            slope_hi: t3 - t2,
        }
    }

    /// Interpolate between end values y0, y1 with end slopes m0, m1 (per interval length).
    fn blend(&self, y0: f64, y1: f64, m0: f64, m1: f64) -> f64 {
        self.value_lo * y0 + self.value_hi * y1 + self.slope_lo * m0 + self.slope_hi * m1
    }
}

/// The standard's kinetic temperature above 86 km, K (isothermal to 91 km, elliptical to 110 km,
/// linear to 120 km, exponential toward T∞ above). Written so that +∞ gives T∞, not NaN.
fn kinetic_temperature_k(altitude_km: f64) -> f64 {
    if altitude_km <= Z_ELLIPSE_START_KM {
        T_ISOTHERMAL_K
    } else if altitude_km < Z_LINEAR_START_KM {
        let x = (altitude_km - Z_ELLIPSE_START_KM) / ELLIPSE_HALF_WIDTH_KM;
        T_ELLIPSE_CENTRE_K + ELLIPSE_A_K * (1.0 - x * x).sqrt()
    } else if altitude_km <= Z_EXPONENTIAL_START_KM {
        T_LINEAR_START_K + LINEAR_LAPSE_K_PER_KM * (altitude_km - Z_LINEAR_START_KM)
    } else {
        let r = US76_EARTH_RADIUS_KM + Z_EXPONENTIAL_START_KM;
        let xi = r * (1.0 - r / (US76_EARTH_RADIUS_KM + altitude_km));
        T_INFINITY_K
            - (T_INFINITY_K - T_EXPONENTIAL_START_K) * (-EXPONENTIAL_LAMBDA_PER_KM * xi).exp()
    }
}

/// The standard's M/M0 at a geometric altitude, linear between its 0.5 km entries; 1 below 80 km.
fn molecular_weight_ratio(altitude_km: f64) -> f64 {
    let x = (altitude_km - MOLECULAR_WEIGHT_RATIO_START_KM) / MOLECULAR_WEIGHT_RATIO_STEP_KM;
    let last = MOLECULAR_WEIGHT_RATIO.len() - 1;
    if x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    if x >= last as f64 {
        return MOLECULAR_WEIGHT_RATIO[last];
    }
    let i = x as usize;
    let f = x - i as f64;
    MOLECULAR_WEIGHT_RATIO[i] + f * (MOLECULAR_WEIGHT_RATIO[i + 1] - MOLECULAR_WEIGHT_RATIO[i])
}

/// Geopotential altitude H = r0·z/(r0 + z) with the standard's r0, ft.
fn geopotential_from_geometric_ft(altitude_ft: f64) -> f64 {
    let r0 = US76_EARTH_RADIUS_M / M_PER_FT;
    r0 * altitude_ft / (r0 + altitude_ft)
}

/// Geometric altitude z = r0·H/(r0 − H), ft.
fn geometric_from_geopotential_ft(geopotential_ft: f64) -> f64 {
    let r0 = US76_EARTH_RADIUS_M / M_PER_FT;
    r0 * geopotential_ft / (r0 - geopotential_ft)
}

fn km_to_ft(km: f64) -> f64 {
    km * 1000.0 / M_PER_FT
}

fn ft_to_km(ft: f64) -> f64 {
    ft * M_PER_FT / 1000.0
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod tabulated_tests;
