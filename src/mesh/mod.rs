//! Surface reconstruction: mesh types, ball pivoting, cleaning, quad remeshing, metrics.
