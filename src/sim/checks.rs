//! Consistency checks of a run ("never silently wrong"): what in a deck disagrees with
//! itself before it flies, and what in a flight went outside what its deck describes. Each
//! finding names the cells involved and what to change; they join the flight's warnings, so
//! the terminal, the Critical Events sheet and the JSON `warnings` all show them.
//!
//! Before the flight: the powered phase against its thrust table (the schedule, not the table,
//! ends the burn, model §7), the title and motor names against the tables, the propellant
//! weight against the motor file of a motor skyaero knows by name. After it: phases the impact
//! cut off (a chute that never opened), Mach and altitude beyond the drag and wind tables (their
//! end values are held, model §6, §9), a descent under a chute faster than the ascent, a
//! chute opening above the dynamic-pressure limit, and a chute with a trigger that did not open
//! by it (model §7).

use super::event::Event;
use super::flight::{CriticalEvent, Flight};
use crate::convert::{designations, known_motor};
use crate::deck::{
    powered_phases, Deck, DeployTrigger, PhaseId, PhaseKind, Provenance, Stage, Warning,
    WarningCode, WindComponent,
};
use crate::physics::atmosphere::SEA_LEVEL_PRESSURE_PSF;

/// A deck with the provenance its messages name cells from: the checks read the deck through
/// it and ask it for cells.
pub struct Checked<'a> {
    /// The deck checked.
    pub deck: &'a Deck,
    /// Where its values came from.
    pub cells: &'a Provenance,
}

impl std::ops::Deref for Checked<'_> {
    type Target = Deck;
    fn deref(&self) -> &Deck {
        self.deck
    }
}

/// A powered phase may outlast its thrust table by this much, s, or this fraction of the burn
/// time, before the schedule is said to disagree with it (a table's last point is often a
/// little before the schedule's round number).
const POWERED_SLACK_S: f64 = 0.1;
const POWERED_SLACK_FRACTION: f64 = 0.02;
/// A thrust table whose impulse or burn time differs from the named motor's by more than this
/// fraction is not that motor.
const MOTOR_TOLERANCE: f64 = 0.05;
/// Propellant weight tolerance against a motor file, as `convert` uses.
const PROPELLANT_TOLERANCE: f64 = 0.01;

/// The checks of the deck alone.
pub fn before_flight(deck: &Checked) -> Vec<Warning> {
    let mut out = Vec::new();
    for (i, stage) in deck.stages.iter().enumerate() {
        if stage.has_motor() {
            out.extend(powered_phase(deck, i, stage));
            out.extend(named_motor(deck, i, stage));
        }
    }
    out.extend(title_motors(deck));
    out.extend(impact_below_site(deck));
    out
}

/// The checks of the flight against its deck.
pub fn after_flight(deck: &Checked, flight: &Flight) -> Vec<Warning> {
    let mut out = Vec::new();
    out.extend(cut_off_phases(deck, flight));
    out.extend(drag_ranges(deck, flight));
    out.extend(wind_range(deck, flight));
    out.extend(chute_descent(deck, flight));
    out.extend(chute_openings(deck, flight));
    out.extend(chute_triggers(deck, flight));
    out
}

/// How far below the launch site a ground launch's impact altitude may lie before it is said
/// to be one left behind when the site moved, ft (a range's impact area may lie a little lower).
const IMPACT_BELOW_SITE_FT: f64 = 100.0;

/// A rocket launched from the ground whose desired impact altitude lies well below the launch
/// site: a flight to it lasts longer than one to the ground it left (often the site was moved
/// and the impact altitude left as it was).
fn impact_below_site(deck: &Checked) -> Option<Warning> {
    let first = PhaseId::all().find(|&p| deck.phase(p).enabled)?;
    if first.kind() != PhaseKind::Launcher {
        return None;
    }
    let site = deck.initial.altitude_ft;
    let impact = deck.initial.impact_altitude_ft;
    (impact < site - IMPACT_BELOW_SITE_FT).then(|| {
        let (s, i) = (
            cell_of(deck, "initial.altitude_ft"),
            cell_of(deck, "initial.impact_altitude_ft"),
        );
        Warning::at(
            WarningCode::ImpactAltitude,
            vec![i.clone(), s.clone()],
            format!(
                "the desired impact altitude ({i}: {impact:.0} ft MSL) is {:.0} ft below the \
                 launch site ({s}: {site:.0} ft MSL): the flight is flown down to it, past the \
                 ground it left; set the impact altitude to the ground at the impact point",
                site - impact
            ),
        )
    })
}

/// The last enabled phase runs until impact whatever its duration.
fn last_enabled(deck: &Checked) -> Option<PhaseId> {
    PhaseId::all().filter(|&p| deck.phase(p).enabled).last()
}

/// The cell a deck field came from (`Input!D50`), or the field path for a deck without origins.
fn cell_of(deck: &Checked, field: &str) -> String {
    deck.cells.cell_of(field)
}

fn duration_cell(deck: &Checked, p: PhaseId) -> String {
    cell_of(deck, &format!("phases[{}].duration_s", p.index()))
}

fn stage_cell(deck: &Checked, i: usize, field: &str) -> String {
    cell_of(deck, &format!("stages[{i}].{field}"))
}

/// Trapezoidal impulse of a thrust table between two times from ignition, lbf·s.
fn table_impulse(stage: &Stage, from: f64, to: f64) -> f64 {
    stage
        .thrust
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (lo, hi) = (a.time_s.max(from), b.time_s.min(to));
            if hi <= lo || b.time_s <= a.time_s {
                return 0.0;
            }
            let at = |t: f64| {
                a.thrust_lbf
                    + (b.thrust_lbf - a.thrust_lbf) * (t - a.time_s) / (b.time_s - a.time_s)
            };
            0.5 * (at(lo) + at(hi)) * (hi - lo)
        })
        .sum()
}

/// The burn the schedule gives against the thrust table's length.
fn powered_phase(deck: &Checked, i: usize, stage: &Stage) -> Option<Warning> {
    let (powered, counted) = powered_phases(i);
    if !deck.phase(powered).enabled || last_enabled(deck) == Some(powered) {
        return None;
    }
    let scheduled: f64 = counted
        .iter()
        .filter(|&&p| deck.phase(p).enabled)
        .map(|&p| deck.phase(p).duration_s)
        .sum();
    let table_end = stage.thrust.last()?.time_s;
    let mut cells: Vec<String> = counted
        .iter()
        .filter(|&&p| deck.phase(p).enabled)
        .map(|&p| duration_cell(deck, p))
        .collect();
    let table = stage_cell(deck, i, "thrust");
    cells.push(table.clone());
    let n = i + 1;
    let durations = cells[..cells.len() - 1].join(" + ");
    let message = if scheduled < table_end - 1e-6 {
        let lost = table_impulse(stage, scheduled, table_end);
        let total = table_impulse(stage, 0.0, table_end);
        format!(
            "stage {n}'s powered phase ends {scheduled:.3} s after ignition ({durations}) but its \
             thrust table ({table}) runs to {table_end:.3} s: burnout_{n} at {scheduled:.3} s cuts \
             off {lost:.1} of the table's {total:.1} lbf·s; set the powered duration to \
             {table_end:.3} s"
        )
    } else if scheduled > table_end + POWERED_SLACK_S.max(POWERED_SLACK_FRACTION * table_end) {
        format!(
            "stage {n}'s powered phase lasts {scheduled:.3} s from ignition ({durations}) but its \
             thrust table ({table}) ends at {table_end:.3} s: the motor gives no thrust for the \
             last {:.3} s, yet burnout_{n} is reported at {scheduled:.3} s after ignition; set the \
             powered duration to {table_end:.3} s",
            scheduled - table_end
        )
    } else {
        return None;
    };
    Some(Warning {
        code: WarningCode::PoweredPhaseSchedule,
        cells,
        message,
    })
}

/// A stage whose motor name names a motor skyaero knows: its table and propellant weight
/// against that motor's file.
fn named_motor(deck: &Checked, i: usize, stage: &Stage) -> Option<Warning> {
    let known = known_motor(&stage.motor_name)?;
    let name_cell = stage_cell(deck, i, "motor_name");
    let table = stage_cell(deck, i, "thrust");
    let n = i + 1;
    let theirs = &known.curve;
    let their_end = theirs.points.last().map_or(0.0, |p| p.time_s);
    let mut their_impulse = theirs.integrated().total_impulse_lbf_s;
    if stage.thrust_is_vacuum {
        // The file is sea-level thrust; the table vacuum: Tvac = T_SL + p0·A_e (model §5).
        their_impulse += SEA_LEVEL_PRESSURE_PSF * stage.nozzle_exit_area_ft2 * their_end;
    }
    let our_end = stage.thrust.last().map_or(0.0, |p| p.time_s);
    let our_impulse = table_impulse(stage, 0.0, our_end);
    let differs = |a: f64, b: f64| (a - b).abs() > MOTOR_TOLERANCE * b.abs();
    if differs(our_impulse, their_impulse) || differs(our_end, their_end) {
        return Some(Warning {
            code: WarningCode::MotorMismatch,
            message: format!(
                "stage {n}'s thrust table ({table}: {our_impulse:.1} lbf·s over {our_end:.3} s) \
                 is not the {} its motor name ({name_cell}: \"{}\") names ({their_impulse:.1} \
                 lbf·s over {their_end:.3} s, {}): change the motor name or the table",
                theirs.motor_name,
                stage.motor_name,
                known.source()
            ),
            cells: vec![table, name_cell],
        });
    }
    let stated = theirs.stated.propellant_weight_lb?;
    let wp = stage.propellant_weight_lb;
    ((wp - stated).abs() > PROPELLANT_TOLERANCE * stated).then(|| {
        let cell = stage_cell(deck, i, "propellant_weight_lb");
        Warning {
            code: WarningCode::MotorMismatch,
            message: format!(
                "stage {n}'s propellant weight W_p ({cell}) is {wp:.3} lb but the motor file of \
                 the {} named in {name_cell} ({}) states {stated:.3} lb: the Isp is ∫T dt / W_p and the mass falls by W_p over the \
                 burn (model §5), so check W_p",
                theirs.motor_name,
                known.source()
            ),
            cells: vec![cell, name_cell],
        }
    })
}

/// A motor the title names that no stage's motor name carries (a motor swapped in, the title
/// left as it was).
fn title_motors(deck: &Checked) -> Option<Warning> {
    let stage_designations: Vec<String> = deck
        .stages
        .iter()
        .flat_map(|s| designations(&s.motor_name))
        .collect();
    if stage_designations.is_empty() {
        return None;
    }
    let stale: Vec<String> = designations(&deck.title)
        .into_iter()
        .filter(|d| !stage_designations.contains(d))
        .collect();
    if stale.is_empty() {
        return None;
    }
    let title = cell_of(deck, "title");
    let motors: Vec<String> = deck
        .stages
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.motor_name.is_empty())
        .map(|(i, s)| {
            format!(
                "stage {}: \"{}\" ({})",
                i + 1,
                s.motor_name,
                stage_cell(deck, i, "motor_name")
            )
        })
        .collect();
    let mut cells = vec![title.clone()];
    cells.extend((0..deck.stages.len()).map(|i| stage_cell(deck, i, "motor_name")));
    Some(Warning {
        code: WarningCode::TitleMotor,
        message: format!(
            "the title ({title}) names {} but no stage's motor is one ({}): update the title",
            stale.join(", "),
            motors.join("; ")
        ),
        cells,
    })
}

/// What a chute phase's deployment waits for, with the cells that say so.
fn deployment(deck: &Checked, p: PhaseId, flight: &Flight) -> (String, Vec<String>) {
    let c = &deck.chutes;
    let (chute, key, trigger, trigger_key) = match p.kind() {
        PhaseKind::Drogue => (&c.drogue, "drogue", c.drogue_trigger, "drogue_trigger"),
        PhaseKind::Main => (&c.main, "main", c.main_trigger, "main_trigger"),
        _ => (&c.pre_ignition, "pre_ignition", DeployTrigger::Schedule, ""),
    };
    match (trigger, chute.deploy_time_s) {
        (DeployTrigger::Apogee, _) => {
            let cell = cell_of(deck, &format!("chutes.{trigger_key}.at"));
            (format!("its apogee trigger ({cell})"), vec![cell])
        }
        (DeployTrigger::DescentAltitude { altitude_agl_ft }, _) => {
            let cell = cell_of(deck, &format!("chutes.{trigger_key}.altitude_agl_ft"));
            (
                format!("its trigger at {altitude_agl_ft:.0} ft AGL on descent ({cell})"),
                vec![cell],
            )
        }
        (DeployTrigger::Schedule, Some(t)) => {
            let cell = cell_of(deck, &format!("chutes.{key}.deploy_time_s"));
            (format!("its deployment time {t:.3} s ({cell})"), vec![cell])
        }
        (DeployTrigger::Schedule, None) => scheduled_start(deck, p, flight),
    }
}

/// When the phase schedule would have started `p`: at the scheduled end of the last phase
/// flown (its start plus its duration; the powered phase after the launcher from the launcher's
/// start, model §7), plus the durations of the enabled phases between that never flew.
fn scheduled_start(deck: &Checked, p: PhaseId, flight: &Flight) -> (String, Vec<String>) {
    let flown = flight
        .phases
        .iter()
        .filter(|s| s.start_s.is_some() && s.number < p.0)
        .max_by(|a, b| {
            a.start_s
                .unwrap_or(0.0)
                .total_cmp(&b.start_s.unwrap_or(0.0))
        });
    let Some(last) = flown else {
        return ("its place in the phase schedule".into(), vec![]);
    };
    let id = PhaseId(last.number);
    let mut start = last.start_s.unwrap_or(0.0);
    let mut cells = vec![duration_cell(deck, id)];
    let mut duration = deck.phase(id).duration_s;
    if id == PhaseId(4) && deck.phase(PhaseId(3)).enabled {
        if let Some(s) = flight
            .phases
            .get(PhaseId(3).index())
            .and_then(|s| s.start_s)
        {
            start = s;
            duration += deck.phase(PhaseId(3)).duration_s;
            cells.insert(0, duration_cell(deck, PhaseId(3)));
        }
    }
    let mut after = String::new();
    for q in (id.0 + 1..p.0)
        .map(PhaseId)
        .filter(|&q| deck.phase(q).enabled)
    {
        duration += deck.phase(q).duration_s;
        after.push_str(&format!(
            ", then phase {} for {:.3} s",
            q.0,
            deck.phase(q).duration_s
        ));
        cells.push(duration_cell(deck, q));
    }
    (
        format!(
            "its scheduled start at {:.3} s (phase {} from {start:.3} s for {:.3} s{after}; {})",
            start + duration,
            id.0,
            duration - after_total(deck, id, p),
            cells.join(", ")
        ),
        cells,
    )
}

/// The durations of the enabled phases strictly between `from` and `to`, s.
fn after_total(deck: &Checked, from: PhaseId, to: PhaseId) -> f64 {
    (from.0 + 1..to.0)
        .map(PhaseId)
        .filter(|&q| deck.phase(q).enabled)
        .map(|q| deck.phase(q).duration_s)
        .sum()
}

/// Enabled phases the impact came before: above all, chutes that never opened.
fn cut_off_phases(deck: &Checked, flight: &Flight) -> Vec<Warning> {
    let impact = &flight.impact;
    // Phases a deployment time skipped lie before the last phase flown; only those after it
    // were cut off by the impact.
    let Some(last_flown) = flight
        .phases
        .iter()
        .filter(|s| s.start_s.is_some())
        .map(|s| s.number)
        .max()
    else {
        return Vec::new();
    };
    let missed: Vec<PhaseId> = flight
        .phases
        .iter()
        .filter(|s| s.enabled && s.start_s.is_none() && s.number > last_flown)
        .map(|s| PhaseId(s.number))
        .collect();
    let at = format!(
        "the flight impacted at {:.3} s at {:.1} ft/s",
        impact.time_s, impact.velocity_fps
    );
    let mut out = Vec::new();
    for &p in missed.iter().filter(|p| p.is_chute()) {
        let (when, mut cells) = deployment(deck, p, flight);
        let what = match p.kind() {
            PhaseKind::Drogue => "drogue parachute",
            PhaseKind::Main => "main parachute",
            _ => "pre-ignition parachute",
        };
        cells.push(duration_cell(deck, p));
        out.push(Warning {
            code: WarningCode::PhaseNeverFlown,
            message: format!(
                "the {what} never opened: {at}, before {when}; deploy it earlier (or by trigger) \
                 or check the phase durations"
            ),
            cells,
        });
    }
    let others: Vec<PhaseId> = missed.iter().copied().filter(|p| !p.is_chute()).collect();
    if !others.is_empty() {
        let names: Vec<String> = others.iter().map(|p| p.to_string()).collect();
        out.push(Warning {
            code: WarningCode::PhaseNeverFlown,
            message: format!(
                "{at}, before enabled phase(s) {} could fly; check the phase durations",
                names.join(", ")
            ),
            cells: others.iter().map(|&p| duration_cell(deck, p)).collect(),
        });
    }
    out
}

/// The stage flying each Solution row (chute phases keep the stage before them), with the row.
fn stage_rows(flight: &Flight) -> impl Iterator<Item = (usize, &super::flight::SolutionRow)> {
    let mut stage = 1;
    flight.rows.iter().map(move |r| {
        if let Some(s) = PhaseId(r.phase).stage() {
            stage = s;
        }
        (stage, r)
    })
}

/// Mach beyond a stage's drag table: Cd is held at the table's end (model §6).
fn drag_ranges(deck: &Checked, flight: &Flight) -> Vec<Warning> {
    let mut out = Vec::new();
    for (i, stage) in deck.stages.iter().enumerate() {
        let (Some(first), Some(last)) = (stage.drag.first(), stage.drag.last()) else {
            continue;
        };
        let n = i + 1;
        let rows = || stage_rows(flight).filter(|(s, _)| *s == n).map(|(_, r)| r);
        let Some(fastest) = rows().max_by(|a, b| a.mach.total_cmp(&b.mach)) else {
            continue;
        };
        // The tracked maxima are exact (between printed rows).
        let peak = flight
            .events
            .iter()
            .filter(|e| matches!(e.event, Event::MaxMach | Event::MaxMachDescent))
            .filter(|e| stage_of(flight, e) == n)
            .map(|e| (e.mach, e.time_s))
            .fold((fastest.mach, fastest.talo_s), |m, e| {
                if e.0 > m.0 {
                    e
                } else {
                    m
                }
            });
        let table = stage_cell(deck, i, "drag");
        if peak.0 > last.mach + 1e-9 {
            out.push(Warning {
                code: WarningCode::BeyondDragTable,
                message: format!(
                    "stage {n} flew to Mach {:.3} (at {:.3} s) but its drag table ({table}) ends \
                     at Mach {:.3}: Cd {:.4} (its last row) was held for the {:.3} Mach beyond \
                     it; extend the table",
                    peak.0,
                    peak.1,
                    last.mach,
                    last.cd_power_on,
                    peak.0 - last.mach
                ),
                cells: vec![table.clone()],
            });
        }
        // Tables that start a little above Mach 0 are normal; a late start is not.
        let slowest = rows()
            .filter(|r| r.phase != 3)
            .map(|r| r.mach)
            .fold(f64::INFINITY, f64::min);
        if first.mach > 0.1 && slowest < first.mach - 1e-9 {
            out.push(Warning {
                code: WarningCode::BeyondDragTable,
                message: format!(
                    "stage {n} flew at Mach {slowest:.3} but its drag table ({table}) starts at \
                     Mach {:.3}: Cd {:.4} (its first row) was held for the {:.3} Mach below it; \
                     extend the table",
                    first.mach,
                    first.cd_power_on,
                    first.mach - slowest
                ),
                cells: vec![table],
            });
        }
    }
    out
}

/// The stage flying at an event's time.
fn stage_of(flight: &Flight, e: &CriticalEvent) -> usize {
    stage_rows(flight)
        .take_while(|(_, r)| r.talo_s <= e.time_s)
        .last()
        .map_or(1, |(s, _)| s)
}

/// Altitude beyond the wind profile: the end values are held (model §9).
fn wind_range(deck: &Checked, flight: &Flight) -> Option<Warning> {
    let w = &deck.wind;
    if w.component == WindComponent::None {
        return None;
    }
    let top = w.profile.last()?;
    let agl = flight.apogee.altitude_ft - deck.initial.impact_altitude_ft;
    (agl > top.altitude_agl_ft + 1e-6).then(|| {
        let cell = cell_of(deck, "wind.profile");
        Warning {
            code: WarningCode::BeyondWindTable,
            message: format!(
                "the flight reached {agl:.0} ft AGL (apogee) but the wind profile ({cell}) ends at \
                 {:.0} ft: its last row ({:.2} ft/s north, {:.2} ft/s east) was held for the \
                 {:.0} ft above it; extend the profile",
                top.altitude_agl_ft,
                top.north_fps,
                top.east_fps,
                agl - top.altitude_agl_ft
            ),
            cells: vec![cell],
        }
    })
}

/// The chute a chute phase flies.
fn chute_key(p: PhaseId) -> &'static str {
    match p.kind() {
        PhaseKind::Drogue => "drogue",
        PhaseKind::Main => "main",
        _ => "pre_ignition",
    }
}

/// A descent under a chute faster than the ascent ever was: the chute is too small, opens too
/// late, or its Cd or diameter is mistyped.
fn chute_descent(deck: &Checked, flight: &Flight) -> Option<Warning> {
    let apogee = flight.apogee.time_s;
    if !apogee.is_finite() {
        return None;
    }
    let ascent = flight
        .rows
        .iter()
        .filter(|r| r.talo_s <= apogee)
        .map(|r| r.velocity_fps)
        .fold(0.0, f64::max);
    let fastest = flight
        .rows
        .iter()
        .filter(|r| r.talo_s > apogee && PhaseId(r.phase).is_chute())
        .max_by(|a, b| a.velocity_fps.total_cmp(&b.velocity_fps))?;
    (fastest.velocity_fps > ascent).then(|| {
        let key = chute_key(PhaseId(fastest.phase));
        let cells = vec![
            cell_of(deck, &format!("chutes.{key}.diameter_ft")),
            cell_of(deck, &format!("chutes.{key}.cd")),
        ];
        Warning {
            code: WarningCode::FastChuteDescent,
            message: format!(
                "under the {} chute the descent reached {:.1} ft/s at {:.3} s, faster than the \
                 ascent's maximum {ascent:.1} ft/s: check the chute's diameter and Cd ({}) and \
                 when it opens",
                key.replace('_', "-"),
                fastest.velocity_fps,
                fastest.talo_s,
                cells.join(", ")
            ),
            cells,
        }
    })
}

/// Chutes opening above the dynamic-pressure limit (`options.chute_opening_limit_psf`).
fn chute_openings(deck: &Checked, flight: &Flight) -> Vec<Warning> {
    let limit = deck.options.chute_opening_limit_psf;
    let limit_cell = cell_of(deck, "options.chute_opening_limit_psf");
    flight
        .events
        .iter()
        .filter(|e| e.dynamic_pressure_psf > limit)
        .filter_map(|e| {
            let phase = match e.event {
                Event::DrogueDeploy => PhaseId(12),
                Event::MainDeploy => PhaseId(13),
                Event::PreIgnitionChute => PhaseId(2),
                _ => return None,
            };
            let (when, mut cells) = deployment(deck, phase, flight);
            cells.push(limit_cell.clone());
            Some(Warning {
                code: WarningCode::ChuteOpeningLoad,
                message: format!(
                    "the {} chute opens at {:.1} lbf/ft² ({:.1} ft/s at {:.3} s, by {when}), above \
                     the opening limit of {limit:.1} lbf/ft² ({limit_cell}): open it where the \
                     rocket is slower, or state the chute's rating as the limit",
                    chute_key(phase).replace('_', "-"),
                    e.dynamic_pressure_psf,
                    e.velocity_fps,
                    e.time_s
                ),
                cells,
            })
        })
        .collect()
}

/// A chute with a trigger (apogee, a descent altitude) that did not open by it, so it did not
/// open where its user expects (model §7): the phase before it ended by its duration first and
/// the schedule opened it; a later chute's trigger fired first and skipped its phase; or its
/// trigger altitude lies above the apogee, so the altitude never falls to it. A chute the
/// impact came before is `cut_off_phases`' to report.
fn chute_triggers(deck: &Checked, flight: &Flight) -> Vec<Warning> {
    let c = &deck.chutes;
    let mut out = Vec::new();
    for (p, trigger, delay) in [
        (PhaseId(12), c.drogue_trigger, c.drogue_trigger_delay_s),
        (PhaseId(13), c.main_trigger, c.main_trigger_delay_s),
    ] {
        if trigger == DeployTrigger::Schedule || !deck.phase(p).enabled {
            continue;
        }
        let key = chute_key(p);
        let apogee = &flight.apogee;
        if let DeployTrigger::DescentAltitude { altitude_agl_ft } = trigger {
            let top = apogee.altitude_ft - deck.initial.impact_altitude_ft;
            if apogee.time_s.is_finite() && altitude_agl_ft >= top {
                let cell = cell_of(deck, &format!("chutes.{key}_trigger.altitude_agl_ft"));
                out.push(Warning::at(
                    WarningCode::ChuteTrigger,
                    vec![cell.clone()],
                    format!(
                        "the {key} chute's trigger altitude ({cell}: {altitude_agl_ft:.0} ft AGL) \
                         is above the apogee ({top:.0} ft AGL at {:.3} s): the altitude never \
                         falls to it on the way down, so the trigger never fires; give a trigger \
                         altitude below the apogee, or trigger the {key} chute at apogee",
                        apogee.time_s
                    ),
                ));
                continue;
            }
        }
        let Some(opened) = flight.phases.get(p.index()).and_then(|s| s.start_s) else {
            out.extend(skipped_by_a_later_chute(deck, p, flight));
            continue;
        };
        let delay = delay.unwrap_or(0.0);
        let fires = match trigger {
            DeployTrigger::Apogee => apogee.time_s.is_finite().then_some(apogee.time_s),
            DeployTrigger::DescentAltitude { altitude_agl_ft } => {
                descent_crossing(flight, deck.initial.impact_altitude_ft + altitude_agl_ft)
            }
            DeployTrigger::Schedule => None,
        };
        let Some(fires) = fires else { continue };
        let slack = deck
            .steps
            .general_s
            .max(deck.steps.drogue_s)
            .max(deck.steps.main_s)
            + 1e-6;
        if opened >= fires + delay - slack {
            continue;
        }
        out.push(opened_by_the_schedule(
            deck, p, flight, opened, fires, delay,
        ));
    }
    out
}

/// A triggered chute the schedule opened before its trigger (and delay) would have.
fn opened_by_the_schedule(
    deck: &Checked,
    p: PhaseId,
    flight: &Flight,
    opened: f64,
    fires: f64,
    delay: f64,
) -> Warning {
    let key = chute_key(p);
    let (when, mut cells) = deployment(deck, p, flight);
    let mut expected = match (deck.chutes, p.kind()) {
        (c, PhaseKind::Drogue) if c.drogue_trigger == DeployTrigger::Apogee => {
            format!("the apogee is at {fires:.3} s")
        }
        (c, PhaseKind::Main) if c.main_trigger == DeployTrigger::Apogee => {
            format!("the apogee is at {fires:.3} s")
        }
        _ => format!("the altitude falls to it at {fires:.3} s"),
    };
    if delay > 0.0 {
        let cell = cell_of(deck, &format!("chutes.{key}_trigger_delay_s"));
        expected.push_str(&format!(
            " and its delay ({cell}: {delay:.3} s) opens it at {:.3} s",
            fires + delay
        ));
        cells.push(cell);
    }
    let before = flight
        .phases
        .iter()
        .filter(|s| s.number < p.0 && s.start_s.is_some_and(|t| t <= opened))
        .max_by(|a, b| {
            a.start_s
                .unwrap_or(0.0)
                .total_cmp(&b.start_s.unwrap_or(0.0))
        });
    let fix = match before {
        Some(b) => {
            let cell = duration_cell(deck, PhaseId(b.number));
            let fix = format!(
                "phase {} before it ends by its duration ({cell}: {:.3} s); give phase {} a \
                 duration that outlasts the trigger (9999 s lets the trigger end it)",
                b.number,
                deck.phase(PhaseId(b.number)).duration_s,
                b.number
            );
            cells.push(cell);
            fix
        }
        None => "check the phase durations".into(),
    };
    Warning {
        code: WarningCode::ChuteTrigger,
        message: format!(
            "the {key} chute opened at {opened:.3} s by the phase schedule, before {when} would \
             open it ({expected}): {fix}"
        ),
        cells,
    }
}

/// A triggered chute whose phase never flew because a later chute opened first (its trigger,
/// or its deployment time, came before this chute's trigger).
fn skipped_by_a_later_chute(deck: &Checked, p: PhaseId, flight: &Flight) -> Option<Warning> {
    let later = flight
        .phases
        .iter()
        .filter(|s| s.number > p.0 && s.start_s.is_some() && PhaseId(s.number).is_chute())
        .min_by(|a, b| {
            a.start_s
                .unwrap_or(0.0)
                .total_cmp(&b.start_s.unwrap_or(0.0))
        })?;
    let q = PhaseId(later.number);
    let (when, mut cells) = deployment(deck, p, flight);
    let (other, other_cells) = deployment(deck, q, flight);
    cells.extend(other_cells);
    Some(Warning {
        code: WarningCode::ChuteTrigger,
        message: format!(
            "the {} chute never opened: the {} chute opened first, at {:.3} s by {other}, before \
             {when} fired, and its phase skips the {} chute's; open the {} chute later than the \
             {}",
            chute_key(p),
            chute_key(q),
            later.start_s.unwrap_or(0.0),
            chute_key(p),
            chute_key(q),
            chute_key(p)
        ),
        cells,
    })
}

/// The first time after apogee the flight's rows come down to `altitude_ft` (MSL), by linear
/// interpolation between the rows about it.
fn descent_crossing(flight: &Flight, altitude_ft: f64) -> Option<f64> {
    let apogee = flight.apogee.time_s;
    let mut above: Option<&super::flight::SolutionRow> = None;
    for r in flight.rows.iter().filter(|r| r.talo_s >= apogee) {
        if r.altitude_ft <= altitude_ft {
            return Some(match above {
                Some(a) if a.altitude_ft > r.altitude_ft => {
                    let f = (a.altitude_ft - altitude_ft) / (a.altitude_ft - r.altitude_ft);
                    a.talo_s + f * (r.talo_s - a.talo_s)
                }
                _ => r.talo_s,
            });
        }
        above = Some(r);
    }
    None
}
