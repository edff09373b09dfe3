//! The numerical core's integration tests, one test binary: section aerodynamics, the blade
//! structure, the aeroelastic system and its sweeps (docs/MODEL.md §2-§6). One binary instead of
//! one per file, because each test binary links the whole dependency graph.

#[path = "../common/mod.rs"]
mod common;

mod blade_phase;
mod calibration;
mod cancellation;
mod collective;
mod fast_dense_sweep;
mod fast_periodicity;
mod fast_returning_wake;
mod flutter_sweep;
mod flutter_verdict;
mod lag_aerodynamics;
mod reduced_kernel;
mod returning_wake;
mod section_aerodynamics;
mod sensitivities;
mod setup_reuse;
mod shared_solutions;
mod structure_beam;
mod structure_definitions;
mod structure_modes_analysis;
mod verdict_cases;
