//! Geodesic paths as polylines on the surface (in progress).
