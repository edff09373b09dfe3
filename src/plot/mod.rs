//! SVG pictures of analysis results, for a design review: [`render_svg`].
//!
//! Pure: an [`AnalysisOutput`] in, SVG text out, no I/O. Every line is labelled at its end in its
//! own colour, so that the picture reads without a legend hunt; non-finite values leave gaps.
//! Every line stays inside its panel, marked where it leaves the scale; an end label sits at its
//! line's end unless crowding moves it, and then a leader joins them ([`labels`]).
//!
//! Elements carry classes (and `data-label`, `data-kind`) that tests and style sheets use:
//! `track`, `clipped`, `leader`, `end-label`, `onset`/`offset`, `onset-label`, `unstable-root`,
//! `unstable-span`, `low-confidence`, `halo`.
//!
//! The pictures read the same in browsers, resvg and librsvg/cairo: text room is measured from
//! above ([`labels::text_width`]) and long captions wrap; a label over lines has its white halo
//! as a separate element under it ([`labels::halo`]), not `paint-order`, which some renderers
//! ignore (tests/plot_svg/rendering.rs renders every shipped example in two of them).
//!
//! | kind | picture | file |
//! |---|---|---|
//! | `flutter_sweep` | frequency and damping ratio against the sweep parameter, per model, onsets by kind, unstable roots | [`sweep`] |
//! | `modes` | Campbell (fan) diagram with the per-rev lines | [`fan`] |
//! | `frequency_response` | amplitude and phase of the lift deficiency, references dashed | [`section`] |
//! | `pitch_step` | effective angle of attack and pitch against time | [`section`] |

/// `[(name, value), …]` attribute lists for [`svg::Svg`], each value converted by `Value::from`.
macro_rules! attrs {
    ($($name:literal => $value:expr),* $(,)?) => {
        &[$(($name, $crate::plot::svg::Value::from($value))),*]
    };
}

pub mod axes;
pub mod fan;
pub mod labels;
pub mod section;
pub mod svg;
pub mod sweep;

use crate::analysis::AnalysisOutput;

/// The picture of any analysis result, as a standalone SVG document.
pub fn render_svg(output: &AnalysisOutput) -> String {
    match output {
        AnalysisOutput::FlutterSweep(o) => sweep::render(o),
        AnalysisOutput::Modes(o) => fan::render(o),
        // the calibrated blade's fan plot at the targets' speeds
        AnalysisOutput::Calibration(o) => fan::render(&o.calibrated_modes),
        AnalysisOutput::FrequencyResponse(o) => section::render_frequency_response(o),
        AnalysisOutput::PitchStep(o) => section::render_pitch_step(o),
    }
}
