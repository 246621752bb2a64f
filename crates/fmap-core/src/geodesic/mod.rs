//! Geodesic distances on triangle meshes (exact, heat method, Dijkstra) and farthest-point sampling.
