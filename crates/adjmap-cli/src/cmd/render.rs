//! `adjmap render MESH [--field FILE] -o PNG`.

use anyhow::{Context, Result};
use std::process::ExitCode;
use viz::render::{render_mesh, RenderOptions, UpAxis, View};

use crate::args::{Cli, RenderArgs, UpArg, ViewArg};
use crate::common;

/// Runs `adjmap render`.
pub fn run(cli: &Cli, a: &RenderArgs) -> Result<ExitCode> {
    let mesh = mesh_io::read_mesh(&a.mesh).context("cannot read mesh")?;
    mesh_io::check_finite(&mesh, &a.mesh)?;
    let field = a
        .field
        .as_ref()
        .map(|p| common::read_field(p, mesh.n_vertices()))
        .transpose()?;
    let mut o = RenderOptions::default();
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
    img.save_png(&a.out)
        .with_context(|| format!("{}: cannot write PNG", a.out.display()))?;
    if cli.json {
        println!(
            "{}",
            serde_json::json!({ "out": a.out.display().to_string(), "width": a.size, "height": a.size })
        );
    } else {
        println!("wrote {}", a.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
