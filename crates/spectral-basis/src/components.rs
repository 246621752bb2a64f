//! Connected components of a triangle mesh (union–find over face edges).

use mesh_io::TriMesh;

/// Number of connected components of the face graph, counting only
/// vertices that appear in at least one face. Cost O(n + f·α(n)).
pub fn count_components(mesh: &TriMesh) -> usize {
    let n = mesh.n_vertices();
    let mut parent: Vec<usize> = (0..n).collect();
    let mut used = vec![false; n];
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for f in &mesh.faces {
        let v = f.map(|i| i as usize);
        if v.iter().any(|&i| i >= n) {
            continue;
        }
        for &i in &v {
            used[i] = true;
        }
        for e in 0..2 {
            let (a, b) = (find(&mut parent, v[e]), find(&mut parent, v[e + 1]));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    (0..n)
        .filter(|&i| used[i] && find(&mut parent, i) == i)
        .count()
}
