//! Point clouds and non-manifold meshes through `adjmap match`, end to end.
//!
//! - A FAUST-style fixture pair (5.7k vertices, identity ground truth)
//!   written as two XYZ point clouds, the target's points shuffled: the map
//!   is indexed by the points in file order, its exact error (evaluated by
//!   `adjmap eval` on the meshes the points came from) is within 1.5× of
//!   the map `adjmap match` computes from the meshes themselves, and the
//!   error `adjmap match` reports itself (k-NN graph geodesics) is close to
//!   the exact one.
//! - A mesh with 5 % non-manifold edges is matched with the robust
//!   Laplacian (chosen automatically), and refused with `--laplacian cotan`.

mod common;

use common::{adjmap, write};
use mesh_io::TriMesh;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn full_fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/full/faust")
        .join(name)
}

/// A deterministic permutation of `0..n` (`perm[new] = old`).
fn shuffle(n: usize) -> Vec<usize> {
    let mut perm: Vec<usize> = (0..n).collect();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for i in (1..n).rev() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        perm.swap(i, (state % (i as u64 + 1)) as usize);
    }
    perm
}

fn xyz(points: &[[f64; 3]]) -> String {
    points
        .iter()
        .map(|p| format!("{:.9} {:.9} {:.9}\n", p[0], p[1], p[2]))
        .collect()
}

fn json_of(o: &std::process::Output) -> serde_json::Value {
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON line")
}

#[test]
fn point_clouds_are_matched_within_1_5x_of_the_meshes() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    let (a, b) = (
        full_fixture("tr_reg_000.off"),
        full_fixture("tr_reg_011.off"),
    );
    let src = mesh_io::read_mesh(&a).unwrap();
    let tgt = mesh_io::read_mesh(&b).unwrap();
    let n = tgt.n_vertices();
    // target points shuffled: cloud point j = mesh vertex perm[j]
    let perm = shuffle(n);
    let mut inv = vec![0usize; n];
    for (j, &v) in perm.iter().enumerate() {
        inv[v] = j;
    }
    let tgt_points: Vec<[f64; 3]> = perm.iter().map(|&v| tgt.positions[v]).collect();
    let shuffled_tgt = TriMesh::new(
        tgt_points.clone(),
        tgt.faces
            .iter()
            .map(|f| f.map(|v| inv[v as usize] as u32))
            .collect(),
    );
    let src_xyz = write(dir, "src.xyz", xyz(&src.positions));
    let tgt_xyz = write(dir, "tgt.xyz", xyz(&tgt_points));
    let tgt_off = dir.join("tgt_shuffled.off");
    mesh_io::write_mesh(&tgt_off, &shuffled_tgt).unwrap();
    let gt: String = (0..n).map(|i| format!("{}\n", inv[i])).collect();
    let gt = write(dir, "gt.txt", gt);
    let run = |args: &[&std::ffi::OsStr]| {
        let o = adjmap(dir).arg("--json").args(args).output().unwrap();
        json_of(&o)
    };
    let os = |s: &Path| s.as_os_str().to_owned();
    let cloud = run(&[
        "match".as_ref(),
        &os(&src_xyz),
        &os(&tgt_xyz),
        "-o".as_ref(),
        &os(&dir.join("cloud")),
        "--gt".as_ref(),
        &os(&gt),
        "--no-pictures".as_ref(),
    ]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("cloud/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["settings"]["laplacian"]["src"], "point-cloud");
    assert_eq!(summary["settings"]["laplacian"]["tgt"], "point-cloud");
    let map = mesh_io::read_vertex_map(dir.join("cloud/map.txt"), Some(n)).unwrap();
    assert_eq!(map.len(), src.n_vertices());
    // the cloud map, evaluated exactly on the meshes the points came from
    let exact = run(&[
        "eval".as_ref(),
        &os(&dir.join("cloud/map.txt")),
        "--src".as_ref(),
        &os(&a),
        "--tgt".as_ref(),
        &os(&tgt_off),
        "--gt".as_ref(),
        &os(&gt),
    ]);
    let mesh = run(&[
        "match".as_ref(),
        &os(&a),
        &os(&b),
        "-o".as_ref(),
        &os(&dir.join("mesh")),
        "--gt-identity".as_ref(),
        "--no-pictures".as_ref(),
    ]);
    let e_cloud = exact["mean_geodesic_error"].as_f64().unwrap();
    let e_graph = cloud["mean_geodesic_error"].as_f64().unwrap();
    let e_mesh = mesh["mean_geodesic_error"].as_f64().unwrap();
    eprintln!("cloud {e_cloud:.4} (graph geodesics {e_graph:.4}), mesh {e_mesh:.4}");
    assert!(
        e_cloud <= 1.5 * e_mesh,
        "cloud {e_cloud:.4} vs mesh {e_mesh:.4}"
    );
    // the approximate evaluator is close to the exact one on a clean sampling
    assert!(
        (e_graph - e_cloud).abs() <= 0.25 * e_cloud,
        "graph {e_graph:.4} vs exact {e_cloud:.4}"
    );
}

#[test]
fn a_mesh_with_5_percent_non_manifold_edges_is_matched() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    let base = mesh_io::read_mesh(common::fixture("faust/tr_reg_000.off")).unwrap();
    let n_edges = 3 * base.n_faces() / 2;
    // fins on distinct edges; each makes one of the edges non-manifold
    // (and adds two boundary edges); one add_fins call keeps its fins
    // apart (about 4.4 % here), a second one adds more
    let once = mesh_gen::remesh::add_fins(&base, n_edges / 10, 7);
    let finned = mesh_gen::remesh::add_fins(&once, n_edges / 100, 8);
    let v = mesh_io::validate(&finned);
    let frac = v.non_manifold_edges as f64 / v.n_edges as f64;
    assert!((0.05..0.1).contains(&frac), "{frac}");
    let path = dir.join("finned.off");
    mesh_io::write_mesh(&path, &finned).unwrap();
    let tgt = common::fixture("faust/tr_reg_001.off");
    let mut c = adjmap(dir);
    c.arg("--json")
        .arg("match")
        .arg(&path)
        .arg(&tgt)
        .arg("-o")
        .arg(dir.join("out"))
        .arg("--no-pictures")
        .args(common::SMALL_MATCH_ARGS);
    let line = json_of(&c.output().unwrap());
    assert!(line["coverage"].as_f64().unwrap() > 0.0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["settings"]["laplacian"]["src"], "robust");
    assert_eq!(summary["settings"]["laplacian"]["tgt"], "cotan");
    // the map: one target vertex per source vertex, fin apices included
    let map = mesh_io::read_vertex_map(dir.join("out/map.txt"), None).unwrap();
    assert_eq!(map.len(), finned.n_vertices());
    // the cotangent Laplacian refuses it, naming the file and the way out
    let o = adjmap(dir)
        .arg("match")
        .arg(&path)
        .arg(&tgt)
        .arg("-o")
        .arg(dir.join("refused"))
        .args(["--laplacian", "cotan"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("finned.off") && text.contains("--laplacian robust"),
        "{text}"
    );
}

#[test]
fn validate_points_a_cloud_to_the_commands_that_take_it() {
    let tmp = TempDir::new().unwrap();
    let mesh = mesh_io::read_mesh(common::fixture("faust/tr_reg_000.off")).unwrap();
    let cloud = write(tmp.path(), "c.xyz", xyz(&mesh.positions));
    let o = adjmap(tmp.path())
        .arg("validate")
        .arg(&cloud)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("no faces (a point cloud"), "{text}");
    assert!(
        text.contains("take it as it is") && !text.contains("--fix"),
        "{text}"
    );
}
