//! The window's panels pinned as pictures: the control panel in each colour
//! mode, the plots of one gas and the compare view's, drawn by egui_kittest
//! through wgpu on the software adapter (llvmpipe) and compared with the
//! PNGs in `tests/snapshots/`. A change of layout fails here; when it is
//! meant, `UPDATE_SNAPSHOTS=1 cargo test --release --test ui_snapshots`
//! writes the new pictures and fails (look at them, commit them, run again
//! without it: a run with the variable set never passes).
//!
//! The gases are stepped a fixed number of driving periods (no wall clock),
//! so every run draws the same data.

use egui_kittest::{Harness, SnapshotOptions, SnapshotResults};
use granular_gas::app::simulation_thread::{SimCommand, Snapshot, Worker};
use granular_gas::app::ui::{Controls, SideControls, contrast};
use granular_gas::physics::{Params, Preset};
use granular_gas::picture::ColorMode;

/// With `UPDATE_SNAPSHOTS` set, egui_kittest writes the pictures instead of
/// comparing them: such a run rewrites, and then fails here, so that no
/// test run passes without a comparison.
fn not_rewriting() {
    assert!(
        std::env::var_os("UPDATE_SNAPSHOTS").is_none(),
        "UPDATE_SNAPSHOTS is set: the pictures in tests/snapshots were rewritten, not compared; \
         look at them, and run the tests again without it"
    );
}

/// A few wrong pixels are tolerated: text edges may differ by a pixel
/// between Mesa builds.
fn options() -> SnapshotOptions {
    SnapshotOptions::default().max_failed_pixels(40)
}

/// The fig3 gas (N = 1089, δ = 1, r = 0.9) or its contrast, after `steps`
/// driving periods, with the cluster measure on.
fn snapshot_of(params: Params, steps: usize) -> Snapshot {
    let mut w = Worker::new(params);
    w.reset();
    w.apply(SimCommand::SetClusterMeasure(true));
    for _ in 0..steps {
        w.apply(SimCommand::Step);
        // one snapshot a step, as the window takes them: the cluster
        // measure's series grows with each
        w.snapshot();
    }
    // the distribution's fit is otherwise remade by the wall clock
    w.refresh_distribution();
    w.snapshot().expect("a snapshot")
}

fn fig3() -> Params {
    Preset::find("fig3").unwrap().params()
}

fn harness<'a>(
    size: (f32, f32),
    controls: Controls,
    mut draw: impl FnMut(&mut egui::Ui, &mut Controls) + 'a,
) -> Harness<'a, Controls> {
    Harness::builder()
        .with_size(egui::vec2(size.0, size.1))
        .with_options(options())
        .with_context_setup(|ctx| {
            granular_gas::app::window::install_fonts(ctx);
            ctx.tessellation_options_mut(|o| o.feathering = false);
        })
        .wgpu()
        .build_ui_state(move |ui, c| draw(ui, c), controls)
}

#[test]
fn the_control_panel_in_each_colour_mode() {
    let mut results = SnapshotResults::new();
    for (mode, name) in [
        (ColorMode::Uniform, "panel_uniform"),
        (ColorMode::Speed, "panel_speed"),
        (ColorMode::Structure, "panel_order"),
    ] {
        let mut c = Controls::new(fig3(), Some("fig3".into()));
        c.color_mode = mode;
        let mut h = harness((340.0, 700.0), c, |ui, c| c.panel(ui));
        h.run();
        h.snapshot(name);
        results.extend_harness(&mut h);
    }
    results.unwrap();
    not_rewriting();
}

#[test]
fn the_plots_of_one_gas() {
    let s = snapshot_of(fig3(), 3000);
    let c = Controls::new(fig3(), Some("fig3".into()));
    let mut h = harness((380.0, 760.0), c, move |ui, c| c.plots(ui, &[Some(&s)]));
    h.run();
    h.snapshot("plots_one_gas");
    not_rewriting();
}

#[test]
fn the_compare_view_panel_and_plots() {
    let left = snapshot_of(fig3(), 3000);
    let right = snapshot_of(contrast(&fig3()), 3000);
    let mut c = Controls::new(fig3(), Some("fig3".into()));
    c.open_second(SideControls::new(contrast(&fig3()), None));
    let mut h = harness((340.0 + 380.0, 760.0), c, move |ui, c| {
        ui.columns(2, |cols| {
            c.panel(&mut cols[0]);
            c.plots(&mut cols[1], &[Some(&left), Some(&right)]);
        });
    });
    h.run();
    h.snapshot("compare_view");
    not_rewriting();
}
