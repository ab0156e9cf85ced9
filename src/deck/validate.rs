//! Deck validation: every impossible input is reported with the field, its origin (the workbook
//! cell when the deck came from one) and what was expected, all at once, before a run starts.

use super::{Deck, PhaseId, PhaseKind, Provenance, Stage, WindComponent, PHASE_COUNT};

/// One problem with one input value.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    /// Field path in the deck, e.g. `stages[0].reference_area_ft2`.
    pub field: String,
    /// Where the value came from (`Input!C12 (Sref)`) or the field path.
    pub origin: String,
    /// What is wrong and what was expected.
    pub message: String,
}

/// All problems found in a deck.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", render(.0))]
pub struct DeckError(pub Vec<Issue>);

impl DeckError {
    /// The same issues, each naming the cell its value came from where `provenance` knows it.
    pub fn locate(self, provenance: &Provenance) -> DeckError {
        DeckError(
            self.0
                .into_iter()
                .map(|i| Issue {
                    origin: provenance.origin_of(&i.field),
                    ..i
                })
                .collect(),
        )
    }
}

fn render(issues: &[Issue]) -> String {
    let mut out = format!("the deck has {} invalid input(s):", issues.len());
    for i in issues {
        out.push_str(&format!("\n  {}: {}", i.origin, i.message));
    }
    out
}

/// Most rows a thrust, drag or wind table may have. Measured curves have tens to thousands of
/// points; a table past this is a generated or damaged file, and would cost its size in memory
/// many times over in the output workbook's Input sheet.
pub const MAX_TABLE_ROWS: usize = 1_000_000;

/// Collects issues while walking the deck.
struct Checker<'a> {
    deck: &'a Deck,
    issues: Vec<Issue>,
}

impl Checker<'_> {
    fn fail(&mut self, field: &str, message: impl Into<String>) {
        self.issues.push(Issue {
            field: field.to_string(),
            origin: field.to_string(),
            message: message.into(),
        });
    }

    /// A finite number within [lo, hi].
    fn range(&mut self, field: &str, v: f64, lo: f64, hi: f64, what: &str) {
        if !v.is_finite() || v < lo || v > hi {
            self.fail(field, format!("{what} must be in [{lo}, {hi}], found {v}"));
        }
    }

    /// A finite number greater than zero.
    fn positive(&mut self, field: &str, v: f64, what: &str) {
        if !v.is_finite() || v <= 0.0 {
            self.fail(field, format!("{what} must be a number > 0, found {v}"));
        }
    }

    /// A finite number ≥ 0.
    fn non_negative(&mut self, field: &str, v: f64, what: &str) {
        if !v.is_finite() || v < 0.0 {
            self.fail(field, format!("{what} must be a number ≥ 0, found {v}"));
        }
    }

    /// A table of at most [`MAX_TABLE_ROWS`] rows; a longer one is reported (once, not row by
    /// row) and false returned.
    fn table_length(&mut self, field: &str, rows: usize, what: &str) -> bool {
        if rows <= MAX_TABLE_ROWS {
            return true;
        }
        self.fail(
            field,
            format!(
                "the {what} has {rows} rows, more than the {MAX_TABLE_ROWS} a table may have; \
                 thin it out (a few thousand points describe any measured curve)"
            ),
        );
        false
    }

    fn finite(&mut self, field: &str, v: f64, what: &str) {
        if !v.is_finite() {
            self.fail(field, format!("{what} must be a finite number, found {v}"));
        }
    }
}

impl Deck {
    /// Check the deck; `Err` lists every invalid input with its origin.
    pub fn validate(&self) -> Result<(), DeckError> {
        let mut c = Checker {
            deck: self,
            issues: Vec::new(),
        };
        check_site(&mut c);
        check_phases(&mut c);
        check_steps_and_chutes(&mut c);
        for (i, stage) in self.stages.iter().enumerate() {
            check_stage(&mut c, i, stage);
        }
        check_wind(&mut c);
        check_options(&mut c);
        if c.issues.is_empty() {
            Ok(())
        } else {
            Err(DeckError(c.issues))
        }
    }

    /// The stages that fly: those with at least one enabled phase (1-based numbers).
    /// A deck that enables only recovery phases flies its whole stack under the chute.
    pub fn stages_flown(&self) -> Vec<usize> {
        let flown: Vec<usize> = (1..=3)
            .filter(|&n| PhaseId::all().any(|id| id.stage() == Some(n) && self.phase(id).enabled))
            .collect();
        if flown.is_empty() {
            (1..=self.stages.len().min(3)).collect()
        } else {
            flown
        }
    }
}

fn check_site(c: &mut Checker) {
    let d = c.deck;
    c.range(
        "site.launch_temperature_f",
        d.site.launch_temperature_f,
        -150.0,
        200.0,
        "launch site temperature (°F)",
    );
    c.range(
        "site.latitude_deg",
        d.site.latitude_deg,
        -90.0,
        90.0,
        "geodetic latitude (deg)",
    );
    if let Some(lon) = d.site.longitude_deg {
        c.range(
            "site.longitude_deg",
            lon,
            -180.0,
            180.0,
            "longitude (deg, east positive)",
        );
    }
    let i = &d.initial;
    c.range(
        "initial.altitude_ft",
        i.altitude_ft,
        -1500.0,
        3.3e6,
        "initial altitude (ft MSL)",
    );
    c.finite("initial.range_ft", i.range_ft, "initial range (ft)");
    c.finite("initial.vx_fps", i.vx_fps, "initial Vx (ft/s)");
    c.finite("initial.vz_fps", i.vz_fps, "initial Vz (ft/s)");
    c.range(
        "initial.quadrant_elevation_deg",
        i.quadrant_elevation_deg,
        1.0,
        90.0,
        "quadrant elevation QE (deg)",
    );
    c.non_negative(
        "initial.physical_launcher_length_ft",
        i.physical_launcher_length_ft,
        "physical launcher length (ft)",
    );
    c.positive(
        "initial.yaw_wavelength_ft",
        i.yaw_wavelength_ft,
        "initial yaw wavelength (ft)",
    );
    c.range(
        "initial.impact_altitude_ft",
        i.impact_altitude_ft,
        -1500.0,
        3.3e6,
        "desired impact altitude (ft MSL)",
    );
    c.finite(
        "initial.azimuth_deg",
        i.azimuth_deg,
        "trajectory azimuth (deg)",
    );
    if let Some(l) = i.simulation_launcher_length_ft {
        c.non_negative(
            "initial.simulation_launcher_length_ft",
            l,
            "simulation launcher length (ft)",
        );
    }
    if i.altitude_ft < i.impact_altitude_ft && d.phase(PhaseId(3)).enabled {
        c.fail(
            "initial.impact_altitude_ft",
            format!(
                "a ground launch starts at {} ft but the impact altitude is above it ({} ft)",
                i.altitude_ft, i.impact_altitude_ft
            ),
        );
    }
}

fn check_phases(c: &mut Checker) {
    let d = c.deck;
    if d.stages.is_empty() || d.stages.len() > 3 {
        c.fail(
            "stages",
            format!("expected 1 to 3 stage tables, found {}", d.stages.len()),
        );
        return;
    }
    if d.phases.len() != PHASE_COUNT {
        c.fail(
            "phases",
            format!(
                "expected {PHASE_COUNT} phase rows, found {}",
                d.phases.len()
            ),
        );
        return;
    }
    if !d.phases.iter().any(|p| p.enabled) {
        c.fail("phases", "no phase is enabled (TRUE): nothing to fly");
    }
    for id in PhaseId::all() {
        let p = d.phase(id);
        if p.enabled {
            c.non_negative(
                &format!("phases[{}].duration_s", id.index()),
                p.duration_s,
                &format!("duration of phase {id}"),
            );
        }
    }
    for n in d.stages_flown() {
        let field = format!("stages[{}]", n - 1);
        match d.stage(n) {
            None => c.fail(
                &field,
                format!("stage {n} has enabled phases but the deck has no stage {n} table"),
            ),
            Some(stage) => {
                let powered = PhaseId::all().any(|id| {
                    id.stage() == Some(n)
                        && matches!(id.kind(), PhaseKind::Powered | PhaseKind::Launcher)
                        && d.phase(id).enabled
                });
                if powered && !stage.has_motor() {
                    c.fail(
                        &format!("{field}.thrust"),
                        format!("stage {n} has a powered phase enabled but no thrust table"),
                    );
                }
            }
        }
    }
    let launcher = d.phase(PhaseId(3)).enabled;
    let stage1_coast = d.phase(PhaseId(1)).enabled || d.phase(PhaseId(2)).enabled;
    if launcher && stage1_coast {
        c.fail(
            "phases[2].enabled",
            "phase 3 (on launcher) cannot follow phases 1–2 (air or balloon launch coasting): \
             set phase 3 FALSE for an air launch (manual §3.4)",
        );
    }
}

fn check_steps_and_chutes(c: &mut Checker) {
    let d = c.deck;
    c.range(
        "steps.general_s",
        d.steps.general_s,
        1e-6,
        10.0,
        "general time step (s)",
    );
    c.range(
        "steps.drogue_s",
        d.steps.drogue_s,
        1e-6,
        10.0,
        "drogue time step (s)",
    );
    c.range(
        "steps.main_s",
        d.steps.main_s,
        1e-6,
        10.0,
        "main chute time step (s)",
    );
    let chutes = [
        (PhaseId(2), "pre_ignition", &d.chutes.pre_ignition),
        (PhaseId(12), "drogue", &d.chutes.drogue),
        (PhaseId(13), "main", &d.chutes.main),
    ];
    for (id, name, chute) in chutes {
        if let Some(t) = chute.deploy_time_s {
            c.non_negative(
                &format!("chutes.{name}.deploy_time_s"),
                t,
                &format!("{name} chute deployment time (s TALO)"),
            );
        }
        if d.phase(id).enabled {
            c.positive(
                &format!("chutes.{name}.diameter_ft"),
                chute.diameter_ft,
                &format!("{name} chute diameter (ft)"),
            );
            c.non_negative(
                &format!("chutes.{name}.cd"),
                chute.cd,
                &format!("{name} chute Cd"),
            );
        }
    }
    for (name, delay) in [
        ("drogue", d.chutes.drogue_trigger_delay_s),
        ("main", d.chutes.main_trigger_delay_s),
    ] {
        if let Some(t) = delay {
            c.non_negative(
                &format!("chutes.{name}_trigger_delay_s"),
                t,
                &format!("{name} chute delay after its trigger (s)"),
            );
        }
    }
    c.positive(
        "chutes.inflation_time_constant_s",
        d.chutes.inflation_time_constant_s,
        "chute inflation time constant τ (s)",
    );
}

fn check_stage(c: &mut Checker, i: usize, s: &Stage) {
    let f = |name: &str| format!("stages[{i}].{name}");
    let n = i + 1;
    c.non_negative(
        &f("propellant_weight_lb"),
        s.propellant_weight_lb,
        &format!("stage {n} W_p (lb)"),
    );
    c.non_negative(
        &f("structure_weight_lb"),
        s.structure_weight_lb,
        &format!("stage {n} W_s (lb)"),
    );
    c.non_negative(
        &f("payload_weight_lb"),
        s.payload_weight_lb,
        &format!("stage {n} W_PL (lb)"),
    );
    if s.gross_weight_lb() <= 0.0 {
        c.fail(
            &f("structure_weight_lb"),
            format!("stage {n} weighs nothing: W_p + W_s + W_PL must be > 0"),
        );
    }
    c.non_negative(
        &f("nozzle_exit_area_ft2"),
        s.nozzle_exit_area_ft2,
        &format!("stage {n} nozzle exit area (ft²)"),
    );
    c.positive(
        &f("reference_area_ft2"),
        s.reference_area_ft2,
        &format!("stage {n} S_ref (ft²)"),
    );
    let thrust_rows = c.table_length(
        &f("thrust"),
        s.thrust.len(),
        &format!("stage {n} thrust table"),
    );
    let mut last_t = f64::NEG_INFINITY;
    for (k, p) in s.thrust.iter().enumerate().filter(|_| thrust_rows) {
        // The field is only written out for a row in error: a table may have many rows.
        let field = || format!("stages[{i}].thrust[{k}]");
        if !p.time_s.is_finite() || p.time_s < 0.0 || p.time_s <= last_t {
            c.fail(
                &field(),
                format!(
                    "thrust table time {} s must be ≥ 0 and increase row by row",
                    p.time_s
                ),
            );
        }
        if !p.thrust_lbf.is_finite() || p.thrust_lbf < 0.0 {
            c.fail(
                &field(),
                format!("thrust {} lbf must be a number ≥ 0", p.thrust_lbf),
            );
        }
        last_t = p.time_s;
    }
    if s.has_motor() && s.propellant_weight_lb <= 0.0 {
        c.fail(
            &f("propellant_weight_lb"),
            format!("stage {n} has thrust but no propellant: W_p must be > 0 (Isp = ∫T dt / W_p)"),
        );
    }
    if s.drag.is_empty() {
        c.fail(
            &f("drag"),
            format!("stage {n} drag table is empty: give at least one Mach, Cd row"),
        );
    }
    let drag_rows = c.table_length(&f("drag"), s.drag.len(), &format!("stage {n} drag table"));
    let mut last_m = f64::NEG_INFINITY;
    for (k, p) in s.drag.iter().enumerate().filter(|_| drag_rows) {
        let field = || format!("stages[{i}].drag[{k}]");
        if !p.mach.is_finite() || p.mach < 0.0 || p.mach <= last_m {
            c.fail(
                &field(),
                format!(
                    "drag table Mach {} must be ≥ 0 and increase row by row",
                    p.mach
                ),
            );
        }
        if !p.cd_power_on.is_finite() || p.cd_power_on < 0.0 {
            c.fail(
                &field(),
                format!("power-on Cd {} must be a number ≥ 0", p.cd_power_on),
            );
        }
        if !p.cp_base.is_finite() {
            c.fail(
                &field(),
                format!(
                    "base pressure coefficient {} must be a finite number",
                    p.cp_base
                ),
            );
        }
        last_m = p.mach;
    }
}

fn check_wind(c: &mut Checker) {
    let d = c.deck;
    if d.wind.component != WindComponent::None && d.wind.profile.is_empty() {
        c.fail(
            "wind.profile",
            "a wind component is selected but the wind table is empty",
        );
    }
    let wind_rows = c.table_length("wind.profile", d.wind.profile.len(), "wind table");
    let mut last = f64::NEG_INFINITY;
    for (k, p) in d.wind.profile.iter().enumerate().filter(|_| wind_rows) {
        let field = || format!("wind.profile[{k}]");
        if !p.altitude_agl_ft.is_finite() || p.altitude_agl_ft <= last {
            c.fail(
                &field(),
                format!(
                    "wind altitude {} ft must increase row by row",
                    p.altitude_agl_ft
                ),
            );
        }
        if !p.north_fps.is_finite() || !p.east_fps.is_finite() {
            c.fail(&field(), "wind components must be finite numbers (ft/s)");
        }
        last = p.altitude_agl_ft;
    }
}

fn check_options(c: &mut Checker) {
    let o = c.deck.options;
    c.non_negative(
        "options.print_interval_s",
        o.print_interval_s,
        "print interval (s)",
    );
    c.range(
        "options.max_time_s",
        o.max_time_s,
        1.0,
        1e7,
        "maximum simulated time (s)",
    );
    c.non_negative(
        "options.chute_fine_step_time_constants",
        o.chute_fine_step_time_constants,
        "chute fine-step window (time constants)",
    );
    c.non_negative(
        "options.chute_opening_limit_psf",
        o.chute_opening_limit_psf,
        "chute opening dynamic-pressure limit (lbf/ft²)",
    );
}

#[cfg(test)]
mod tests {
    use crate::deck::example::manual_single_stage;

    #[test]
    fn the_manual_deck_is_valid() {
        manual_single_stage().validate().unwrap();
    }

    #[test]
    fn errors_name_the_field_and_origin() {
        let mut d = manual_single_stage();
        d.stages[0].reference_area_ft2 = -1.0;
        let mut p = crate::deck::Provenance::default();
        p.origins.insert(
            "stages[0].reference_area_ft2".into(),
            "Input!N40 (Sref)".into(),
        );
        let e = d.validate().unwrap_err();
        assert!(
            e.to_string().contains("stages[0].reference_area_ft2"),
            "{e}"
        );
        let e = e.locate(&p);
        assert_eq!(e.0.len(), 1);
        assert!(e.to_string().contains("Input!N40 (Sref)"), "{e}");
        assert!(e.to_string().contains("S_ref"), "{e}");
    }

    #[test]
    fn no_enabled_phase_is_rejected() {
        let mut d = manual_single_stage();
        for p in &mut d.phases {
            p.enabled = false;
        }
        let e = d.validate().unwrap_err();
        assert!(e.to_string().contains("no phase is enabled"), "{e}");
    }

    #[test]
    fn a_table_beyond_the_row_limit_is_refused_once_by_name() {
        let mut d = manual_single_stage();
        let n = super::MAX_TABLE_ROWS + 1;
        d.stages[0].thrust = (0..n)
            .map(|k| crate::deck::ThrustPoint {
                time_s: k as f64 * 1e-5,
                thrust_lbf: 1.0,
            })
            .collect();
        // A bad row is not reported row by row: the length is, once.
        d.stages[0].thrust[1].time_s = 0.0;
        let mut p = crate::deck::Provenance::default();
        p.origins
            .insert("stages[0].thrust".into(), "Input!B40 (thrust table)".into());
        let e = d.validate().unwrap_err().locate(&p);
        assert_eq!(e.0.len(), 1, "{e}");
        assert_eq!(e.0[0].field, "stages[0].thrust");
        let text = e.to_string();
        assert!(text.contains("Input!B40 (thrust table)"), "{text}");
        assert!(
            text.contains("stage 1 thrust table has 1000001 rows"),
            "{text}"
        );
        // At the limit the table is checked row by row as usual.
        d.stages[0].thrust.truncate(super::MAX_TABLE_ROWS);
        let e = d.validate().unwrap_err();
        assert_eq!(e.0.len(), 1, "{e}");
        assert_eq!(e.0[0].field, "stages[0].thrust[1]");
    }

    #[test]
    fn decreasing_thrust_times_are_rejected() {
        let mut d = manual_single_stage();
        d.stages[0].thrust[3].time_s = 0.1;
        let e = d.validate().unwrap_err();
        assert!(e.0.iter().any(|i| i.field == "stages[0].thrust[3]"), "{e}");
    }
}
