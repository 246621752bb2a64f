//! Renders an icosphere coloured by height to `sphere.png` (or the path given).
use viz::render::{render_mesh, RenderOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "sphere.png".into());
    let sphere = mesh_gen::icosphere(4);
    let height: Vec<f64> = sphere.positions.iter().map(|p| p[1] + 0.3 * p[0]).collect();
    let img = render_mesh(&sphere, Some(&height), &RenderOptions::default())?;
    img.save_png(std::path::Path::new(&out))?;
    println!("wrote {out}");
    Ok(())
}
