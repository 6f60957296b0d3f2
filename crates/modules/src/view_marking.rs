//! `View3D`'s `marking::*` parameters: how the raster engine draws hovered and selected
//! groups (Mol*'s highlight and select colours, edge scale, ghost edges); read by frontends
//! through `ferromol_render::view_params::marking_settings`.

use crate::view::View3D;
use ferromol_core::{Color, ModuleBuilder};

/// Declares the `marking::*` parameters with Mol*'s defaults.
pub(crate) fn declare_marking(b: &mut ModuleBuilder<View3D>) {
    b.bool(
        "marking::enabled",
        "draw hover highlight and selection marks",
        true,
    );
    b.color(
        "marking::highlight_color",
        "colour of the hovered element and its outline",
        Color([1.0, 0.4, 0.6, 1.0]),
    );
    b.color(
        "marking::select_color",
        "colour of selected elements and their outline",
        Color([0.2, 1.0, 0.1, 1.0]),
    );
    b.float(
        "marking::tint",
        "how strongly marked elements take the mark colour (0 outline only)",
        0.3,
        0.0,
        1.0,
    );
    b.int(
        "marking::edge_scale",
        "outline width in pixels (0 none)",
        1,
        0,
        8,
    );
    b.float(
        "marking::edge_strength",
        "outline opacity around visible marked parts",
        1.0,
        0.0,
        1.0,
    );
    b.string(
        "marking::selection",
        "atoms drawn as selected, as a selection expression (`index 10:24`, `resname HEM`); \
         `ferromol serve` writes browser clicks here",
        "",
    );
    b.float(
        "marking::ghost",
        "outline opacity of marked parts hidden behind other geometry",
        0.3,
        0.0,
        1.0,
    );
}
