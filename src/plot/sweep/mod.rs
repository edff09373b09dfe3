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
//! Axes are chosen from the data: the damping axis is symmetric about ζ = 0 and scaled to the
//! damping near it and near the onsets (see `damping_axis`); the frequency axis covers the
//! modes from the speeds that matter up (see `frequency_reference_x`). Lines are drawn only inside their panel
//! ([`super::labels::draw_series`]), never silently cut.

mod marks;

use marks::{
    kind_label, low_confidence_rings, mark_crossings, onset_name, symbol_key, unstable_points,
    unstable_roots,
};

use super::axes::{Axis, Panel, format_significant};
use super::labels::{
    SUBTITLE_LINE_PX, Series, caption_lines, draw_series, halo, heading, mode_colours, text_width,
    wrap,
};
use super::svg::Svg;
use crate::aeroelastic::classification::InstabilityKind;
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
/// The damping axis spans at least ±this: a sweep whose modes are all nearly undamped still
/// has a readable scale.
const DAMPING_HALF_SPAN_FLOOR: f64 = 0.02;
/// Room beyond the threshold and the central quartiles on the damping axis, as a multiple of them.
const DAMPING_ROOM: f64 = 1.25;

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

/// Mode names in order of first appearance over all models (their colours: `mode_colours`).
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

/// The caption of a model's column, "Wagner+ (wagner_inflow), n = 1 cyclic, tied with n = 2
/// differential", in `max_width_px`: one line where it fits, else the model and index on the
/// first line and what it is tied with on the second (each wrapped, then cut with an ellipsis).
fn caption_text(
    output: &FlutterSweepOutput,
    model: &ModelResult,
    max_width_px: f64,
) -> Vec<String> {
    let (head, tied) = match &model.blade_phase {
        Some(ph) => (
            format!(
                "{} ({}), n = {} {}",
                model.label,
                model.aero_model.name(),
                ph.index,
                ph.name
            ),
            tied_suffix(output, model),
        ),
        None => (
            format!("{} ({})", model.label, model.aero_model.name()),
            String::new(),
        ),
    };
    let whole = format!("{head}{tied}");
    if text_width(&whole, 13.0) <= max_width_px || tied.is_empty() {
        return wrap(&whole, 13.0, max_width_px, 2);
    }
    let mut lines = wrap(&format!("{head},"), 13.0, max_width_px, 1);
    lines.extend(wrap(tied.trim_start_matches(", "), 13.0, max_width_px, 1));
    lines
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

/// The damping-ratio axis: symmetric about ζ = 0, where flutter is decided, and scaled to the
/// data there. Its half-span is the largest of [`DAMPING_HALF_SPAN_FLOOR`], the threshold (with
/// room beyond it), the central quartiles of every damping value (with room beyond them), and
/// the damping of each onset's mode at the points next to its onset (`near_onsets`, how fast it
/// goes unstable there). A heavily damped mode (ζ up to 1) or a deep instability beyond that is
/// drawn clipped at the edge with a mark, its label carrying an arrow, rather than squeezing
/// the region near zero into a few pixels. ζ lies in [−1, 1] (±1: a real root).
fn damping_axis(values: &[f64], threshold: f64, near_onsets: &[f64]) -> Axis {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let quantile = |q: f64| -> f64 {
        if finite.is_empty() {
            return 0.0;
        }
        let at = q * (finite.len() - 1) as f64;
        let (i, t) = (at.floor() as usize, at.fract());
        let next = finite[(i + 1).min(finite.len() - 1)];
        finite[i] + t * (next - finite[i])
    };
    let quartiles = quantile(0.25).abs().max(quantile(0.75).abs());
    let onsets = near_onsets
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .map(f64::abs)
        .fold(0.0, f64::max);
    let half_span = [
        DAMPING_HALF_SPAN_FLOOR,
        DAMPING_ROOM * threshold.abs(),
        DAMPING_ROOM * quartiles,
        onsets,
    ]
    .into_iter()
    .fold(0.0, f64::max)
    .min(1.0);
    // Finer ticks than the other axes: a tenth of the span is too coarse a step for ζ.
    let axis = Axis::nice(-half_span, half_span, 8);
    Axis {
        lo: axis.lo.max(-1.0),
        hi: axis.hi.min(1.0),
        ..axis
    }
}

/// The damping ratio of each onset's mode at the points of its sweep within two steps of the
/// onset: what the damping axis must show of how the mode goes unstable. The mode is the
/// onset's track, or for a divergence, which no track follows, the mode whose own
/// aerodynamic moment drives it (its coupling, when that is one mode).
fn damping_near_onsets(output: &FlutterSweepOutput, shown: &[&ModelResult]) -> Vec<f64> {
    let mut out = Vec::new();
    for o in &output.onsets {
        let track = match o.kind {
            InstabilityKind::Divergence if !o.coupled_with.contains('-') => &o.coupled_with,
            _ => o.track_name(),
        };
        let Some(model) = shown
            .iter()
            .find(|m| m.aero_model == o.aero_model && m.blade_phase == o.blade_phase)
        else {
            continue;
        };
        let Some(at) = model.points.iter().position(|p| p.value >= o.value) else {
            continue;
        };
        let window = at.saturating_sub(2)..(at + 2).min(model.points.len());
        out.extend(
            model.points[window]
                .iter()
                .flat_map(|p| p.modes.iter().filter(|m| m.name == *track))
                .map(|m| m.damping_ratio),
        );
    }
    out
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
    let colours = mode_colours(&names);
    let shown = output.plotted_results();
    let columns = shown.len().max(1);
    // 360 px leaves a caption 420 px: "Wagner++ (wagner_inflow_periodic), n = 1 cyclic," on
    // its line (the paper's three models and Loewy's are four columns)
    let panel_width = if columns <= 2 { 420.0 } else { 360.0 };
    let stride = panel_width + GUTTER_PX + AXIS_ROOM_PX;
    let width = LEFT_MARGIN_PX + columns as f64 * stride - AXIS_ROOM_PX + 10.0;
    // A caption may take two lines, from its panel's left edge to the next column's tick labels.
    let caption_width = panel_width + GUTTER_PX + AXIS_ROOM_PX - 60.0;
    let summary = onset_summary(output, units);
    let heading_width = width - LEFT_MARGIN_PX - 10.0;
    let summary_lines = wrap(&summary, 12.0, heading_width, 6).len().max(1);
    let top = TOP_PX + (summary_lines - 1) as f64 * SUBTITLE_LINE_PX;
    let damping_top = top + PANEL_HEIGHT_PX + PANEL_GAP_PX;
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
    let damping_axis = damping_axis(
        &damping_values,
        threshold,
        &damping_near_onsets(output, &shown),
    );

    let mut svg = Svg::new(width, height);
    let title = if units.rotor {
        "Flutter sweep: frequency and damping against rotor speed"
    } else {
        "Flutter sweep: frequency and damping against airspeed"
    };
    heading(&mut svg, LEFT_MARGIN_PX, heading_width, title, &summary);

    // Whether any line leaves its panel's scale: the key then explains the mark.
    let mut any_clipped = false;
    for (c, model) in shown.iter().copied().enumerate() {
        let left = LEFT_MARGIN_PX + c as f64 * stride;
        let frequency = Panel {
            left,
            top,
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
        caption_lines(
            &mut svg,
            &frequency,
            &caption_text(output, model, caption_width),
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
            // Every n/rev at least 30 px apart: every 1, 2 or 5 × 10ᵏ-th (a sweep that starts at
            // low speed, or a low nominal speed, puts the per-rev frequencies far above the
            // interesting ones), and only those inside the panel, so that there are at most its
            // height over 30 px of them whatever the speeds.
            let px_per_rev = frequency.height / (frequency_axis.hi - frequency_axis.lo);
            for n in per_rev_lines(frequency_axis.lo, frequency_axis.hi, 30.0 / px_per_rev) {
                frequency.hline(&mut svg, n, "#777777", 1.0, "2 3");
                // Above its line, or below it where above would leave the panel (and meet the
                // caption).
                let above = frequency.py(n) - 3.0;
                let y = if above < frequency.top + 11.0 {
                    frequency.py(n) + 11.0
                } else {
                    above
                };
                let (x, label) = (frequency.right() - 4.0, format!("{n:.0}/rev"));
                halo(&mut svg, x, y, &label, "end", 10.0, false);
                svg.text(
                    x,
                    y,
                    &label,
                    attrs!["fill" => "#666666", "font-size" => 10.0, "text-anchor" => "end"],
                );
            }
        }

        // One line per tracked mode, in the same colour on both panels.
        let series_of = |value: &dyn Fn(&ModeRecord) -> f64| -> Vec<Series> {
            names
                .iter()
                .zip(&colours)
                .map(|(name, &colour)| Series {
                    label: name.clone(),
                    colour,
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
        low_confidence_rings(&mut svg, &frequency, model, units, &names, &colours, true);
        low_confidence_rings(&mut svg, &damping, model, units, &names, &colours, false);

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

/// The per-rev lines inside a frequency axis [`lo`, `hi`] (in per rev): every `step`-th
/// n/rev, `step` the smallest 1, 2 or 5 × 10ᵏ (at least 1) not below `min_step`, and none at
/// all when the axis or the step is not finite. Each line is computed from its index, not by
/// adding steps: at 10¹⁷/rev a step of 1 would add nothing and never end.
fn per_rev_lines(lo: f64, hi: f64, min_step: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && min_step.is_finite() && hi > lo) {
        return Vec::new();
    }
    let magnitude = 10f64.powf(min_step.max(1.0).log10().floor());
    let Some(step) = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= min_step.max(1.0) * (1.0 - 1e-12))
    else {
        return Vec::new();
    };
    let first = (lo / step).ceil().max(1.0);
    let last = (hi / step).floor();
    if last < first {
        return Vec::new();
    }
    // the panel's height over the 30 px spacing is well below this
    let count = ((last - first) as usize + 1).min(64);
    (0..count).map(|k| (first + k as f64) * step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_rev_lines_are_at_most_the_panel_can_space_whatever_the_speeds() {
        // 0 to 10 /rev on 240 px: every rev (24 px a rev is below 30 px, so every 2nd)
        assert_eq!(
            per_rev_lines(0.0, 10.0, 30.0 / 24.0),
            [2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(per_rev_lines(0.0, 4.0, 0.5), [1.0, 2.0, 3.0, 4.0]);
        // a low nominal speed: 10⁷ /rev on the panel, every 2·10⁶-th
        let lines = per_rev_lines(0.0, 1e7, 30.0 * 1e7 / 240.0);
        assert_eq!(lines.len(), 5, "{lines:?}");
        assert_eq!(lines[0], 2e6);
        // a narrow axis far up, where adding a step of 1 would change nothing
        assert!(per_rev_lines(1e17, 1e17 + 1e3, 30.0 * 1e3 / 240.0).len() <= 64);
        assert!(per_rev_lines(0.0, f64::INFINITY, 1.0).is_empty());
        assert!(per_rev_lines(0.0, 1.0, f64::NAN).is_empty());
    }

    #[test]
    fn damping_axis_is_symmetric_and_scaled_to_the_data_near_zero() {
        // Lightly damped modes with one heavily damped (ζ 0.6) and a real root (ζ −1): the axis
        // follows the central values, not the extremes.
        let mut values = vec![0.01, 0.02, 0.03, -0.01, 0.04, 0.02, 0.05, 0.015];
        values.extend([0.6, 0.61, -1.0]);
        let axis = damping_axis(&values, 0.0, &[]);
        assert_eq!(axis.lo, -axis.hi, "{axis:?}");
        assert!(axis.hi >= 0.05 && axis.hi <= 0.1, "{axis:?}");
        // The onset's mode going unstable fast near its onset is shown.
        let axis = damping_axis(&values, 0.0, &[0.02, -0.08]);
        assert!(axis.lo <= -0.08, "{axis:?}");
        // The threshold has room beyond it, and nearly undamped data a readable floor.
        assert!(damping_axis(&values, 0.1, &[]).hi > 0.1);
        let axis = damping_axis(&[0.001, -0.001, 0.0], 0.0, &[]);
        assert!(
            axis.hi >= DAMPING_HALF_SPAN_FLOOR && axis.hi <= 0.05,
            "{axis:?}"
        );
        assert_eq!(damping_axis(&[], 0.0, &[]).lo, -DAMPING_HALF_SPAN_FLOOR);
    }
}
