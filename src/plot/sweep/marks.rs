//! The marks of the flutter-sweep picture beside its lines: onsets by kind and their labels,
//! unstable aerodynamic roots, the tint of the unstable spans, low-confidence rings, and the key
//! of these symbols (the table in [`super`]'s doc says what each shows).

use super::{KEY_ROW_PX, Units};
use crate::aeroelastic::classification::InstabilityKind;
use crate::aeroelastic::tracking::LOW_CONFIDENCE;
use crate::analysis::flutter_sweep::{FlutterSweepOutput, ModelResult, OnsetRecord};
use crate::plot::axes::{Panel, format_significant};
use crate::plot::labels::{halo_text, text_width};
use crate::plot::svg::Svg;

/// Marker colours: flutter black, divergence dark red, an aerodynamic root purple; the unstable
/// roots and the tint of the unstable spans red.
const ONSET_INK: &str = "#111111";
const DIVERGENCE_INK: &str = "#8b0000";
const AERO_INK: &str = "#5b2a86";
const UNSTABLE_ROOT_INK: &str = "#c00000";
const UNSTABLE_TINT: &str = "#f6d5d5";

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
pub(super) fn kind_label(kind: InstabilityKind) -> &'static str {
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
pub(super) fn unstable_roots(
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
pub(super) fn unstable_points(
    svg: &mut Svg,
    panels: [&Panel; 2],
    model: &ModelResult,
    units: Units,
) {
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
pub(super) fn low_confidence_rings(
    svg: &mut Svg,
    panel: &Panel,
    model: &ModelResult,
    units: Units,
    names: &[String],
    colours: &[&'static str],
    per_rev: bool,
) {
    for p in &model.points {
        for m in p.modes.iter().filter(|m| m.low_confidence) {
            let colour = names
                .iter()
                .position(|n| *n == m.name)
                .map_or(colours.first().copied().unwrap_or("#555555"), |i| {
                    colours[i]
                });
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
                           "fill" => "#ffffff", "fill-opacity" => 0.6, "stroke" => colour,
                           "stroke-width" => 1.6],
                );
            }
        }
    }
}

/// Marks the onsets (by kind) and offsets (hollow diamonds) of one model in its two panels and
/// labels the onsets "flutter F2-F3 151 %", "divergence F1-T1 184 %" or "aero root 2.9 m/s"
/// next to their marker in the damping panel, stacked where they crowd.
pub(super) fn mark_crossings(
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
            // Right of the marker, or left of it near the panel's right edge, and never out of
            // the panel (a label wider than the panel is held at its left edge).
            let (left, anchor, tx) = if dx + 9.0 + width < damping.right() {
                (dx + 9.0, "start", dx + 9.0)
            } else if dx - 9.0 - width > damping.left {
                (dx - 9.0 - width, "end", dx - 9.0)
            } else {
                (damping.left + 2.0, "start", damping.left + 2.0)
            };
            // Rows (baselines) above the marker first, then below it, all inside the panel; the
            // first free one is taken (or the first of all when every row is taken).
            let free = |y: f64| {
                !taken
                    .iter()
                    .any(|&(l, r, ty)| (ty - y).abs() < 14.0 && left < r && left + width > l)
            };
            let above = (0..)
                .map(|k| dy - 9.0 - 14.0 * f64::from(k))
                .take_while(|&y| y >= damping.top + 12.0);
            let below = (0..)
                .map(|k| dy + 19.0 + 14.0 * f64::from(k))
                .take_while(|&y| y <= damping.bottom() - 4.0);
            let rows: Vec<f64> = above.chain(below).collect();
            let y = rows
                .iter()
                .copied()
                .find(|&y| free(y))
                .or(rows.first().copied())
                .unwrap_or(dy - 9.0);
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

/// The coupled modes ("F2-F3") as the onsets endpoint names them, with the unstable mode (by
/// content) in front when it is not one of them ("F1 (F2-T1)"). A divergence is named by its
/// coupling alone, the mode whose own aerodynamic moment drives it ("alpha", "T1"): its
/// static shape (`mode`) is mostly the mode the load deflects, and is in the onset's record.
pub(super) fn onset_name(o: &OnsetRecord) -> String {
    if o.kind == InstabilityKind::Divergence || o.coupled_with.split('-').any(|m| m == o.mode) {
        o.coupled_with.clone()
    } else {
        format!("{} ({})", o.mode, o.coupled_with)
    }
}

/// The legend of the symbols (not of the lines: those carry their names), one entry for each
/// symbol the picture uses.
pub(super) fn symbol_key(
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
