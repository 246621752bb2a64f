//! `adjmap render MESH [--field FILE] -o PNG`.

use anyhow::{Context, Result};
use std::process::ExitCode;
use viz::render::{render_mesh, RenderOptions, UpAxis, View};

use crate::args::{Cli, RenderArgs, UpArg, ViewArg};
use crate::common;

/// Runs `adjmap render`.
pub fn run(cli: &Cli, a: &RenderArgs) -> Result<ExitCode> {
    // Limits and the output format before any work.
    let o_default = RenderOptions::default();
    crate::limits::check_render_size(a.size, o_default.supersample)?;
    crate::output::check_extension("-o", &a.out, &["png"])?;
    let mesh = mesh_io::read_mesh(&a.mesh).context("cannot read mesh")?;
    mesh_io::check_finite(&mesh, &a.mesh)?;
    let field = a
        .field
        .as_ref()
        .map(|p| common::read_field(p, mesh.n_vertices()))
        .transpose()?;
    let mut o = o_default;
    o.width = a.size;
    o.height = a.size;
    o.view = match a.view {
        ViewArg::Front => View::Front,
        ViewArg::Back => View::Back,
        ViewArg::Side => View::Side,
    };
    o.up = match a.up {
        UpArg::Y => UpAxis::Y,
        UpArg::Z => UpAxis::Z,
    };
    let img = render_mesh(&mesh, field.as_deref(), &o)
        .with_context(|| format!("{}: rendering", a.mesh.display()))?;
    let mut set = crate::output::OutputSet::new();
    set.write(&a.out, |p| Ok(img.save_png(p)?))?;
    set.commit()?;
    if cli.json {
        outln!(
            "{}",
            serde_json::json!({ "out": a.out.display().to_string(), "width": a.size, "height": a.size })
        );
    } else {
        outln!("wrote {}", a.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
