//! The flutter-sweep picture: for each aerodynamic model a column with the frequency diagram
//! above the damping diagram, both against the sweep parameter; one line per tracked mode in
//! the same colour in every panel; every onset marked and labelled by its kind where it happens.
//!
//! Rotors: per cent of nominal rotor speed on x, frequency per rev with the n/rev lines, the
//! 100 % line. Airstream sweeps: airspeed in m/s on x, frequency in Hz. The columns share their
//! axes, so that models compare at a glance.
//!
//! What the picture shows of the verdict (crate::analysis::flutter_sweep):
//!
//! | what | mark | where |
//! |---|---|---|
//! | flutter onset | filled diamond, label "flutter F1-F2 147 %" | at its frequency; at ζ = threshold |
//! | divergence onset | dark-red square, label "divergence …" | at frequency 0; at ζ = 0 (s = 0) |
//! | aerodynamic onset | purple triangle, label "aero root …" | at its frequency; at ζ = 0 |
//! | damping recovers | hollow diamond | as flutter |
//! | unstable aerodynamic root (Re s > 0) | red ×, a bar on the edge when beyond the axis | ω = \|Im s\| (per rev: ω/Ω), 0 for a real root; ζ = −Re s/\|s\| (−1 for a real root) |
//! | point where not all roots are stable | light red tint over its span | both panels |
//! | line beyond the axis | small triangle on the edge where it leaves; arrow in its label | |
//!
//! Axes are chosen from the data: the damping axis always covers ζ < 0.2 and every negative
//! value (see `damping_axis`); the frequency axis covers the modes from the speeds that matter
//! up (see `frequency_reference_x`). Lines are drawn only inside their panel
//! ([`super::labels::draw_series`]), never silently cut.

use super::axes::{Axis, Panel, format_significant};
use super::labels::{Series, caption, colour, draw_series, halo_text, heading, text_width};
use super::svg::Svg;
use crate::aeroelastic::classification::InstabilityKind;
use crate::aeroelastic::tracking::LOW_CONFIDENCE;
use crate::analysis::flutter_sweep::{
    FlutterSweepOutput, ModeRecord, ModelResult, OnsetRecord, PointRecord,
};

const LEFT_MARGIN_PX: f64 = 78.0;
/// Room right of a panel for the mode labels at the line ends.
const GUTTER_PX: f64 = 64.0;
/// Room left of the next column's panel for its tick labels.
const AXIS_ROOM_PX: f64 = 56.0;
const TOP_PX: f64 = 86.0;
const PANEL_HEIGHT_PX: f64 = 240.0;
const PANEL_GAP_PX: f64 = 52.0;
/// Height of a row of the symbol key.
const KEY_ROW_PX: f64 = 18.0;
/// Damping ratios below this are where flutter is decided: the damping axis always covers them.
const LIGHT_DAMPING: f64 = 0.2;
/// How far above the lightly damped core the damping axis may grow to show more of the data,
/// as a multiple of the core's span (the core keeps at least 1/this of the panel height).
const DAMPING_EXTENSION: f64 = 1.5;
/// Marker colours: flutter black, divergence dark red, an aerodynamic root purple; the unstable
/// roots and the tint of the unstable spans red.
const ONSET_INK: &str = "#111111";
const DIVERGENCE_INK: &str = "#8b0000";
const AERO_INK: &str = "#5b2a86";
const UNSTABLE_ROOT_INK: &str = "#c00000";
const UNSTABLE_TINT: &str = "#f6d5d5";

/// Whether the sweep is over rotor speed (per cent nominal, per rev) or airspeed (m/s, Hz).
#[derive(Clone, Copy)]
struct Units {
    rotor: bool,
}

impl Units {
    fn x(self, p: &PointRecord) -> f64 {
        if self.rotor {
            p.percent_nominal.unwrap_or(f64::NAN)
        } else {
            p.value
        }
    }

    fn onset_x(self, o: &OnsetRecord) -> f64 {
        if self.rotor {
            o.percent_nominal.unwrap_or(f64::NAN)
        } else {
            o.value
        }
    }

    fn frequency(self, frequency_hz: f64, per_rev: Option<f64>) -> f64 {
        if self.rotor {
            per_rev.unwrap_or(f64::NAN)
        } else {
            frequency_hz
        }
    }

    fn x_title(self) -> &'static str {
        if self.rotor {
            "rotor speed [% of nominal]"
        } else {
            "airspeed [m/s]"
        }
    }

    fn y_title(self) -> &'static str {
        if self.rotor {
            "frequency [per rev]"
        } else {
            "frequency [Hz]"
        }
    }

    /// "151 %" or "2.13 m/s".
    fn value_label(self, x: f64) -> String {
        if self.rotor {
            format!("{:.0} %", x)
        } else {
            format!("{} m/s", format_significant(x))
        }
    }
}

/// Mode names in order of first appearance over all models: each keeps one colour everywhere.
fn mode_names(output: &FlutterSweepOutput) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for model in &output.results {
        for p in &model.points {
            for m in &p.modes {
                if !names.contains(&m.name) {
                    names.push(m.name.clone());
                }
            }
        }
    }
    names
}

/// `f(point, mode)` along the sweep for the mode called `name`; NaN where it is absent.
fn trace(
    model: &ModelResult,
    units: Units,
    name: &str,
    f: impl Fn(&ModeRecord) -> f64,
) -> Vec<(f64, f64)> {
    model
        .points
        .iter()
        .map(|p| {
            let y = p.modes.iter().find(|m| m.name == name).map_or(f64::NAN, &f);
            (units.x(p), y)
        })
        .collect()
}

/// The marker of an onset of `kind`, or of a re-stabilisation (`None`): flutter a filled diamond
/// (hollow where damping recovers), divergence a filled square, an aerodynamic root going
/// unstable a filled triangle. Distinct in shape, so that they read in grey print too.
fn onset_marker(svg: &mut Svg, x: f64, y: f64, kind: Option<InstabilityKind>) {
    let r = 6.0;
    let (points, fill, stroke): (Vec<(f64, f64)>, &str, &str) = match kind {
        Some(InstabilityKind::Flutter) => (
            vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y), (x, y - r)],
            ONSET_INK,
            "#ffffff",
        ),
        None => (
            vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y), (x, y - r)],
            "#ffffff",
            ONSET_INK,
        ),
        Some(InstabilityKind::Divergence) => {
            let h = 0.8 * r;
            (
                vec![
                    (x - h, y - h),
                    (x + h, y - h),
                    (x + h, y + h),
                    (x - h, y + h),
                    (x - h, y - h),
                ],
                DIVERGENCE_INK,
                "#ffffff",
            )
        }
        Some(InstabilityKind::Aerodynamic) => (
            vec![
                (x, y - r),
                (x + r, y + 0.8 * r),
                (x - r, y + 0.8 * r),
                (x, y - r),
            ],
            AERO_INK,
            "#ffffff",
        ),
    };
    // The classes let a test (and a style sheet) find the markers by kind.
    let (class, data_kind) = match kind {
        None => ("offset", "flutter"),
        Some(k) => ("onset", kind_name(k)),
    };
    svg.polyline(
        points,
        attrs!["class" => class, "data-kind" => data_kind, "fill" => fill, "stroke" => stroke,
               "stroke-width" => 1.5],
    );
}

/// The serde name of an instability kind, as the output and the markers' `data-kind` spell it.
fn kind_name(kind: InstabilityKind) -> &'static str {
    match kind {
        InstabilityKind::Flutter => "flutter",
        InstabilityKind::Divergence => "divergence",
        InstabilityKind::Aerodynamic => "aerodynamic",
    }
}

/// What an onset label calls its kind.
fn kind_label(kind: InstabilityKind) -> &'static str {
    match kind {
        InstabilityKind::Flutter => "flutter",
        InstabilityKind::Divergence => "divergence",
        InstabilityKind::Aerodynamic => "aero root",
    }
}

/// Where an onset sits in the damping panel: flutter where the damping ratio crosses the
/// threshold; divergence and an aerodynamic root where the real part of the root crosses zero
/// (ζ = 0).
fn onset_damping(o: &OnsetRecord) -> f64 {
    match o.kind {
        InstabilityKind::Flutter => o.damping_threshold,
        InstabilityKind::Divergence | InstabilityKind::Aerodynamic => 0.0,
    }
}

/// A cross (×) where an aerodynamic root has a positive real part: at its frequency (0 for a
/// real root) in the frequency panel and its damping ratio in the damping panel, held at the
/// panel's edge (and then drawn hollow-centred with a bar, `data-clipped`) when the value is
/// beyond the axis, as the damping ratio −1 of a real unstable root usually is.
fn unstable_root_marker(svg: &mut Svg, panel: &Panel, x: f64, y: f64) {
    if !(x.is_finite() && y.is_finite() && panel.x.contains(x)) {
        return;
    }
    let clipped = !panel.y.contains(y);
    let y_shown = y.clamp(panel.y.lo, panel.y.hi);
    let (px, py) = panel.point(x, y_shown);
    let r = 4.0;
    svg.polyline(
        [
            (px - r, py - r),
            (px + r, py + r),
            (px, py),
            (px + r, py - r),
            (px - r, py + r),
        ],
        attrs!["class" => "unstable-root", "data-clipped" => if clipped { "true" } else { "false" },
               "stroke" => UNSTABLE_ROOT_INK, "stroke-width" => 2.0, "stroke-linecap" => "round"],
    );
    if clipped {
        // A bar on the edge: the root is further out than the axis shows.
        let edge = if y > panel.y.hi {
            panel.top
        } else {
            panel.bottom()
        };
        svg.element(
            "line",
            attrs!["class" => "unstable-root-edge", "x1" => px - 5.0, "y1" => edge,
                   "x2" => px + 5.0, "y2" => edge, "stroke" => UNSTABLE_ROOT_INK,
                   "stroke-width" => 3.0],
        );
    }
}

/// The unstable aerodynamic roots of one model in both its panels.
fn unstable_roots(
    svg: &mut Svg,
    frequency: &Panel,
    damping: &Panel,
    model: &ModelResult,
    units: Units,
) {
    for p in &model.points {
        let x = units.x(p);
        for r in p.aerodynamic_roots.iter().filter(|r| r.unstable) {
            let (re, im) = (r.eigenvalue_real, r.eigenvalue_imag.abs());
            let modulus = re.hypot(im);
            // ζ = −Re s / |s|: −1 for a real root with Re s > 0.
            let zeta = if modulus > 0.0 { -re / modulus } else { 0.0 };
            let frequency_hz = im / (2.0 * std::f64::consts::PI);
            // Per rev: ω / Ω, with Ω the sweep value [rad/s] of a rotor sweep.
            let per_rev = (units.rotor && p.value > 0.0).then(|| im / p.value);
            unstable_root_marker(svg, frequency, x, units.frequency(frequency_hz, per_rev));
            unstable_root_marker(svg, damping, x, zeta);
        }
    }
}

/// A light tint over the spans of the sweep where not every root is stable: one rectangle per
/// run of such points, reaching halfway to the stable neighbours on either side (one rectangle,
/// not one per point, so that no seams show between them). It says where the sweep is unstable,
/// whatever the lines show: a root the lines do not carry, such as a real root, counts too.
fn unstable_points(svg: &mut Svg, panels: [&Panel; 2], model: &ModelResult, units: Units) {
    let xs: Vec<f64> = model.points.iter().map(|p| units.x(p)).collect();
    let unstable = |i: usize| !model.points[i].all_stable && xs[i].is_finite();
    let mut i = 0;
    while i < xs.len() {
        if !unstable(i) {
            i += 1;
            continue;
        }
        let first = i;
        while i + 1 < xs.len() && unstable(i + 1) {
            i += 1;
        }
        let last = i;
        i += 1;
        let lo = if first > 0 {
            0.5 * (xs[first - 1] + xs[first])
        } else {
            xs[first]
        };
        let hi = if last + 1 < xs.len() {
            0.5 * (xs[last] + xs[last + 1])
        } else {
            xs[last]
        };
        for panel in panels {
            let (lo, hi) = (lo.max(panel.x.lo), hi.min(panel.x.hi));
            // A lone unstable point at the sweep's end still gets a visible sliver.
            let (left, right) = (panel.px(lo), panel.px(hi).max(panel.px(lo) + 2.0));
            svg.element(
                "rect",
                attrs!["class" => "unstable-span", "data-points" => format!("{}", last - first + 1),
                       "x" => left, "y" => panel.top, "width" => right - left,
                       "height" => panel.height, "fill" => UNSTABLE_TINT, "fill-opacity" => 0.45],
            );
        }
    }
}

/// Hollow rings on the points whose join to the previous point is below the tracking threshold.
fn low_confidence_rings(
    svg: &mut Svg,
    panel: &Panel,
    model: &ModelResult,
    units: Units,
    names: &[String],
    per_rev: bool,
) {
    for p in &model.points {
        for m in p.modes.iter().filter(|m| m.low_confidence) {
            let i = names.iter().position(|n| *n == m.name).unwrap_or(0);
            let y = if per_rev {
                units.frequency(m.frequency_hz, m.frequency_per_rev)
            } else {
                m.damping_ratio
            };
            let (px, py) = panel.point(units.x(p), y);
            if px.is_finite() && py.is_finite() && panel.y.contains(y) {
                svg.element(
                    "circle",
                    attrs!["class" => "low-confidence", "cx" => px, "cy" => py, "r" => 4.5,
                           "fill" => "#ffffff", "fill-opacity" => 0.6, "stroke" => colour(i),
                           "stroke-width" => 1.6],
                );
            }
        }
    }
}

/// Marks the onsets (by kind) and offsets (hollow diamonds) of one model in its two panels and
/// labels the onsets "flutter F2-F3 151 %", "divergence F1-T1 184 %" or "aero root 2.9 m/s"
/// next to their marker in the damping panel, stacked where they crowd.
fn mark_crossings(
    svg: &mut Svg,
    frequency: &Panel,
    damping: &Panel,
    onsets: &[&OnsetRecord],
    offsets: &[&OnsetRecord],
    units: Units,
) {
    let mut taken: Vec<(f64, f64, f64)> = Vec::new(); // label rows: (left, right, y)
    for (records, is_onset) in [(offsets, false), (onsets, true)] {
        for o in records.iter() {
            let kind = is_onset.then_some(o.kind);
            let x = units.onset_x(o);
            let f = units.frequency(o.frequency_hz, o.frequency_per_rev);
            let (fx, fy) = frequency.point(x, f);
            if frequency.x.contains(x) && frequency.y.contains(f) {
                onset_marker(svg, fx, fy, kind);
            }
            let zeta = onset_damping(o);
            let (dx, dy) = damping.point(x, zeta);
            if !(damping.x.contains(x) && damping.y.contains(zeta)) {
                continue;
            }
            onset_marker(svg, dx, dy, kind);
            if !is_onset {
                continue;
            }
            let at = if o.from_sweep_start { "\u{2264} " } else { "" };
            let label = match o.kind {
                InstabilityKind::Aerodynamic => {
                    format!("{} {at}{}", kind_label(o.kind), units.value_label(x))
                }
                _ => format!(
                    "{} {} {at}{}",
                    kind_label(o.kind),
                    onset_name(o),
                    units.value_label(x)
                ),
            };
            let width = text_width(&label, 11.0);
            // Right of the marker, or left of it near the panel's right edge.
            let (left, anchor, tx) = if dx + 9.0 + width < damping.right() {
                (dx + 9.0, "start", dx + 9.0)
            } else {
                (dx - 9.0 - width, "end", dx - 9.0)
            };
            let mut y = dy - 9.0;
            while taken
                .iter()
                .any(|&(l, r, ty)| (ty - y).abs() < 13.0 && left < r && left + width > l)
            {
                y -= 14.0;
            }
            taken.push((left, left + width, y));
            let ink = match o.kind {
                InstabilityKind::Flutter => ONSET_INK,
                InstabilityKind::Divergence => DIVERGENCE_INK,
                InstabilityKind::Aerodynamic => AERO_INK,
            };
            halo_text(svg, tx, y, &label, anchor, ink, "onset-label");
        }
    }
}

/// The coupled modes ("F2-F3") as the onsets endpoint names them, with the unstable mode in
/// front when it is not one of them ("F2 (F1)": the tracked F2 has become mostly F1).
fn onset_name(o: &OnsetRecord) -> String {
    if o.coupled_with.split('-').any(|m| m == o.mode) {
        o.coupled_with.clone()
    } else {
        format!("{} ({})", o.mode, o.coupled_with)
    }
}

/// The legend of the symbols (not of the lines: those carry their names), one entry for each
/// symbol the picture uses.
fn symbol_key(
    svg: &mut Svg,
    x0: f64,
    y0: f64,
    x_max: f64,
    output: &FlutterSweepOutput,
    units: Units,
    any_clipped: bool,
) {
    let mut x = x0;
    let mut y = y0;
    let threshold = output.onsets.first().map_or(0.0, |o| o.damping_threshold);
    let points = || output.results.iter().flat_map(|m| m.points.iter());
    let has_low = points().any(|p| p.modes.iter().any(|m| m.low_confidence));
    let has_unstable_root = points().any(|p| p.aerodynamic_roots.iter().any(|r| r.unstable));
    let has_unstable_point = points().any(|p| !p.all_stable);
    // Entries run on in rows; one that would pass `x_max` starts the next row.
    let mut item = |svg: &mut Svg, draw: &dyn Fn(&mut Svg, f64, f64), text: &str| {
        if x > x0 && x + 12.0 + text_width(text, 11.0) > x_max {
            x = x0;
            y += KEY_ROW_PX;
        }
        draw(svg, x, y);
        svg.text(
            x + 12.0,
            y + 4.0,
            text,
            attrs!["class" => "key", "fill" => "#333333", "font-size" => 11.0],
        );
        x += 12.0 + text_width(text, 11.0) + 18.0;
    };
    for kind in [
        InstabilityKind::Flutter,
        InstabilityKind::Divergence,
        InstabilityKind::Aerodynamic,
    ] {
        if !output.onsets.iter().any(|o| o.kind == kind) {
            continue;
        }
        let text = match kind {
            InstabilityKind::Flutter => {
                format!("flutter (ζ falls below {})", format_significant(threshold))
            }
            InstabilityKind::Divergence => "divergence (real root crosses 0)".to_string(),
            InstabilityKind::Aerodynamic => "aero root goes unstable".to_string(),
        };
        item(svg, &|svg, x, y| onset_marker(svg, x, y, Some(kind)), &text);
    }
    if !output.offsets.is_empty() {
        item(
            svg,
            &|svg, x, y| onset_marker(svg, x, y, None),
            "damping recovers",
        );
    }
    if has_unstable_root {
        item(
            svg,
            &|svg, x, y| {
                svg.polyline(
                    [
                        (x - 4.0, y - 4.0),
                        (x + 4.0, y + 4.0),
                        (x, y),
                        (x + 4.0, y - 4.0),
                        (x - 4.0, y + 4.0),
                    ],
                    attrs!["stroke" => UNSTABLE_ROOT_INK, "stroke-width" => 2.0],
                )
            },
            "unstable aero root (bar: beyond the axis)",
        );
    }
    if has_unstable_point {
        item(
            svg,
            &|svg, x, y| {
                svg.element(
                    "rect",
                    attrs!["x" => x - 6.0, "y" => y - 6.0, "width" => 12.0, "height" => 12.0,
                           "fill" => UNSTABLE_TINT, "stroke" => UNSTABLE_ROOT_INK,
                           "stroke-width" => 0.8],
                )
            },
            "not all roots stable",
        );
    }
    if any_clipped {
        item(
            svg,
            &|svg, x, y| {
                svg.polyline(
                    [
                        (x - 4.5, y + 3.5),
                        (x + 4.5, y + 3.5),
                        (x, y - 3.5),
                        (x - 4.5, y + 3.5),
                    ],
                    attrs!["fill" => "#555555"],
                )
            },
            "line goes on beyond the axis",
        );
    }
    if has_low {
        item(
            svg,
            &|svg, x, y| {
                svg.element(
                    "circle",
                    attrs!["cx" => x, "cy" => y, "r" => 4.5, "fill" => "#ffffff",
                           "stroke" => "#555555", "stroke-width" => 1.6],
                )
            },
            &format!("tracking confidence below {LOW_CONFIDENCE}"),
        );
    }
    if units.rotor {
        item(
            svg,
            &|svg, x, y| {
                svg.element(
                    "line",
                    attrs!["x1" => x - 6.0, "y1" => y, "x2" => x + 6.0, "y2" => y,
                           "stroke" => "#777777", "stroke-width" => 1.2, "stroke-dasharray" => "2 3"],
                )
            },
            "n/rev",
        );
    }
}

/// ", tied with n = 2 differential, 3 cyclic" when the plotted index's first onset is shared
/// by other indices (the same system: drawn once, named for all).
fn tied_suffix(output: &FlutterSweepOutput, model: &ModelResult) -> String {
    let tied: Vec<String> = output
        .first_onsets
        .iter()
        .filter(|o| o.aero_model == model.aero_model && o.blade_phase == model.blade_phase)
        .flat_map(|o| &o.tied_blade_phases)
        .map(|p| format!("{} {}", p.index, p.name))
        .collect();
    if tied.is_empty() {
        String::new()
    } else {
        format!(", tied with n = {}", tied.join(", "))
    }
}

/// "First onset — Wagner: flutter F1-T1 at 2.13 m/s; quasi-steady: divergence …", or that there
/// is none in the range. The first onset of a model is the first of any kind, over every
/// inter-blade phase index of a rotor, named with its index ("n = 1 cyclic").
fn onset_summary(output: &FlutterSweepOutput, units: Units) -> String {
    if output.onsets.is_empty() {
        return format!(
            "No onset (flutter, divergence or aero root) in the swept range ({} model{}).",
            output.aero_models.len(),
            if output.aero_models.len() == 1 {
                ""
            } else {
                "s"
            }
        );
    }
    let parts: Vec<String> = output
        .plotted_results()
        .into_iter()
        .filter_map(|model| {
            let first = output
                .onsets
                .iter()
                .filter(|o| o.aero_model == model.aero_model)
                .min_by(|a, b| units.onset_x(a).total_cmp(&units.onset_x(b)))?;
            let name = match first.kind {
                InstabilityKind::Aerodynamic => String::new(),
                _ => format!(" {}", onset_name(first)),
            };
            // Indices tied with it (the same system) are named too: "(n = 1 cyclic,
            // 2 differential, 3 cyclic)".
            let tied = output
                .first_onsets
                .iter()
                .find(|o| {
                    o.aero_model == first.aero_model
                        && o.blade_phase == first.blade_phase
                        && o.value == first.value
                })
                .map_or(&[][..], |o| &o.tied_blade_phases[..]);
            let phase = first.blade_phase.as_ref().map_or(String::new(), |ph| {
                let names: Vec<String> = std::iter::once(ph)
                    .chain(tied)
                    .map(|p| format!("{} {}", p.index, p.name))
                    .collect();
                format!(" (n = {})", names.join(", "))
            });
            Some(format!(
                "{}: {}{name} at {}{}{phase}",
                model.label,
                kind_label(first.kind),
                if first.from_sweep_start {
                    "\u{2264} "
                } else {
                    ""
                },
                units.value_label(units.onset_x(first)),
            ))
        })
        .collect();
    format!("First onset — {}.", parts.join("; "))
}

/// The damping-ratio axis, chosen from the data so that what decides flutter is never cut:
/// it covers every value below [`LIGHT_DAMPING`] (all the negative ones: the instabilities) and
/// 0 and the threshold, the "core". Values above the core are included while they lie within
/// [`DAMPING_EXTENSION`] times the core's span of its bottom; a value beyond that is far outside
/// (a heavily damped mode, ζ up to 1) and is drawn clipped at the top edge with a mark, its label
/// carrying an arrow, rather than squeezing the core into a sliver of the panel. ζ lies in
/// [−1, 1] (±1: a real root).
fn damping_axis(values: &[f64], threshold: f64) -> Axis {
    let finite = || values.iter().copied().filter(|v| v.is_finite());
    let core_lo = finite().fold(threshold.min(0.0), f64::min);
    let core_hi = finite()
        .filter(|&v| v < LIGHT_DAMPING)
        .fold(threshold.max(0.0), f64::max);
    let limit = core_lo + DAMPING_EXTENSION * (core_hi - core_lo).max(LIGHT_DAMPING);
    let hi = finite().filter(|&v| v <= limit).fold(core_hi, f64::max);
    // Finer ticks than the other axes: a tenth of the span is too coarse a step for ζ.
    let axis = Axis::covering([core_lo, hi], &[0.0, threshold], 8);
    Axis {
        lo: axis.lo.max(-1.0),
        hi: axis.hi.min(1.0),
        ..axis
    }
}

/// The lowest sweep value [% nominal] whose frequencies set the frequency axis of a rotor
/// sweep: the nominal speed, the first onset, or the middle of the sweep, whichever is lowest
/// (but not below the sweep's start). Below it, per-rev frequencies grow as 1/Ω towards zero
/// speed (a sweep from 40 % puts a 6/rev mode at 15/rev) and would squeeze the modes of the
/// speeds that matter into the bottom of the panel; the lines that rise out of the panel there
/// are drawn clipped with a mark.
fn frequency_reference_x(x_lo: f64, x_hi: f64, first_onset: Option<f64>, rotor: bool) -> f64 {
    if !rotor {
        return x_lo;
    }
    let mut reference = 100.0_f64.min(0.5 * (x_lo + x_hi));
    if let Some(onset) = first_onset.filter(|x| x.is_finite()) {
        reference = reference.min(onset);
    }
    reference.max(x_lo)
}

pub fn render(output: &FlutterSweepOutput) -> String {
    let units = Units {
        rotor: output.nominal_rotor_speed_rad_s.is_some(),
    };
    let names = mode_names(output);
    let shown = output.plotted_results();
    let columns = shown.len().max(1);
    let panel_width = if columns <= 2 { 420.0 } else { 330.0 };
    let stride = panel_width + GUTTER_PX + AXIS_ROOM_PX;
    let width = LEFT_MARGIN_PX + columns as f64 * stride - AXIS_ROOM_PX + 10.0;
    let damping_top = TOP_PX + PANEL_HEIGHT_PX + PANEL_GAP_PX;
    // Room below the damping panel for its axis title and two rows of the symbol key.
    let height = damping_top + PANEL_HEIGHT_PX + 78.0 + KEY_ROW_PX;

    // Shared axes over every model, so that the columns compare directly.
    let all_points = || shown.iter().flat_map(|m| m.points.iter());
    // The swept range is exactly the x range: no padding beyond what was computed.
    let (x_lo, x_hi) = all_points()
        .map(|p| units.x(p))
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let x_axis = Axis::exact(x_lo, x_hi, 6);
    let first_onset = output
        .onsets
        .iter()
        .map(|o| units.onset_x(o))
        .filter(|x| x.is_finite())
        .reduce(f64::min);
    let reference_x = frequency_reference_x(x_lo, x_hi, first_onset, units.rotor);
    let frequency_axis = Axis::covering(
        all_points()
            .filter(|p| units.x(p) >= reference_x)
            .flat_map(|p| {
                p.modes
                    .iter()
                    .map(move |m| units.frequency(m.frequency_hz, m.frequency_per_rev))
            })
            .chain(
                output
                    .onsets
                    .iter()
                    .chain(&output.offsets)
                    .map(|o| units.frequency(o.frequency_hz, o.frequency_per_rev)),
            ),
        &[0.0],
        6,
    );
    let threshold = output.onsets.first().map_or(0.0, |o| o.damping_threshold);
    let damping_values: Vec<f64> = all_points()
        .flat_map(|p| p.modes.iter().map(|m| m.damping_ratio))
        .collect();
    let damping_axis = damping_axis(&damping_values, threshold);

    let mut svg = Svg::new(width, height);
    let title = if units.rotor {
        "Flutter sweep: frequency and damping against rotor speed"
    } else {
        "Flutter sweep: frequency and damping against airspeed"
    };
    heading(
        &mut svg,
        LEFT_MARGIN_PX,
        title,
        &onset_summary(output, units),
    );

    // Whether any line leaves its panel's scale: the key then explains the mark.
    let mut any_clipped = false;
    for (c, model) in shown.iter().copied().enumerate() {
        let left = LEFT_MARGIN_PX + c as f64 * stride;
        let frequency = Panel {
            left,
            top: TOP_PX,
            width: panel_width,
            height: PANEL_HEIGHT_PX,
            x: x_axis,
            y: frequency_axis,
            id: format!("sweep-frequency-{c}"),
        };
        let damping = Panel {
            top: damping_top,
            y: damping_axis,
            id: format!("sweep-damping-{c}"),
            ..frequency.clone()
        };
        let y_titles = c == 0;
        caption(
            &mut svg,
            &frequency,
            &match &model.blade_phase {
                Some(ph) => format!(
                    "{} ({}), n = {} {}{}",
                    model.label,
                    model.aero_model.name(),
                    ph.index,
                    ph.name,
                    tied_suffix(output, model)
                ),
                None => format!("{} ({})", model.label, model.aero_model.name()),
            },
        );
        frequency.draw_frame(
            &mut svg,
            "",
            if y_titles { units.y_title() } else { "" },
            true,
        );
        damping.draw_frame(
            &mut svg,
            units.x_title(),
            if y_titles {
                "damping ratio ζ [–]"
            } else {
                ""
            },
            true,
        );

        // Reference lines under the data.
        damping.hline(&mut svg, 0.0, "#222222", 1.3, "none");
        if threshold != 0.0 {
            damping.hline(&mut svg, threshold, "#b00000", 1.0, "6 3");
        }
        if units.rotor {
            for panel in [&frequency, &damping] {
                panel.vline(&mut svg, 100.0, "#444444", 1.2, "7 4");
            }
            if frequency.x.contains(100.0) {
                svg.text(
                    frequency.px(100.0) + 4.0,
                    frequency.top + 12.0,
                    "100 % nominal",
                    attrs!["fill" => "#444444", "font-size" => 10.0],
                );
            }
            // Every n/rev while they are at least 30 px apart, else every 2nd, 5th, … (a sweep
            // that starts at low speed has per-rev frequencies far above the interesting ones).
            let px_per_rev = frequency.height / (frequency_axis.hi - frequency_axis.lo);
            let every = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0]
                .into_iter()
                .find(|k| k * px_per_rev >= 30.0)
                .unwrap_or(100.0);
            let mut n = every;
            while n <= frequency_axis.hi {
                frequency.hline(&mut svg, n, "#777777", 1.0, "2 3");
                svg.text(
                    frequency.right() - 4.0,
                    frequency.py(n) - 3.0,
                    &format!("{n:.0}/rev"),
                    attrs!["fill" => "#666666", "font-size" => 10.0, "text-anchor" => "end",
                           "stroke" => "#ffffff", "stroke-width" => 3.0, "paint-order" => "stroke"],
                );
                n += every;
            }
        }

        // One line per tracked mode, in the same colour on both panels.
        let series_of = |value: &dyn Fn(&ModeRecord) -> f64| -> Vec<Series> {
            names
                .iter()
                .enumerate()
                .map(|(i, name)| Series {
                    label: name.clone(),
                    colour: colour(i),
                    dash: None,
                    width: 2.0,
                    points: trace(model, units, name, value),
                })
                .collect()
        };
        let frequency_series = series_of(&|m| units.frequency(m.frequency_hz, m.frequency_per_rev));
        let damping_series = series_of(&|m| m.damping_ratio);
        // The unstable spans under the lines, the unstable roots over them.
        unstable_points(&mut svg, [&frequency, &damping], model, units);
        any_clipped |= draw_series(&mut svg, &frequency, &frequency_series);
        any_clipped |= draw_series(&mut svg, &damping, &damping_series);
        low_confidence_rings(&mut svg, &frequency, model, units, &names, true);
        low_confidence_rings(&mut svg, &damping, model, units, &names, false);

        let of_this = |o: &&OnsetRecord| {
            o.aero_model == model.aero_model && o.blade_phase == model.blade_phase
        };
        let onsets: Vec<&OnsetRecord> = output.onsets.iter().filter(of_this).collect();
        let offsets: Vec<&OnsetRecord> = output.offsets.iter().filter(of_this).collect();
        unstable_roots(&mut svg, &frequency, &damping, model, units);
        mark_crossings(&mut svg, &frequency, &damping, &onsets, &offsets, units);
    }
    symbol_key(
        &mut svg,
        LEFT_MARGIN_PX,
        height - 16.0 - KEY_ROW_PX,
        width - 10.0,
        output,
        units,
        any_clipped,
    );
    svg.finish()
}
