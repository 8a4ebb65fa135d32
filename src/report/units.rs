//! Units of the summary's quantities, by key, for the report's tables.

/// The unit of a summary key (SI; empty for counts, flags and names).
pub fn unit_of(key: &str) -> &'static str {
    if key == "seconds" || key.ends_with("_seconds") {
        return "s";
    }
    if key.ends_with("_per_second") {
        return "1/s";
    }
    match key {
        "dt" | "end_time" | "time" | "ramp_time" | "output_interval" => "s",
        "area" | "surface_area" => "m²",
        "voxel_size" | "thickness" | "spacing" | "radius" | "length" | "total_length"
        | "max_displacement" | "displacement" | "mean_edge" | "min_edge" | "max_edge" | "span"
        | "rise" | "tolerance" | "height" => "m",
        "max_von_mises" | "von_mises" | "stress" | "yield_stress" => "Pa",
        "mass" | "added_mass" | "total_mass" => "kg",
        "kinetic" | "internal" | "hourglass" | "external_work" | "energy" => "J",
        k if k.ends_with("_deg") || k.ends_with("angle") => "deg",
        k if k.ends_with("_m") => "m",
        k if k.ends_with("_pa") => "Pa",
        k if k.ends_with("_fraction") || k.ends_with("_error") || k.ends_with("ratio") => "1",
        _ => "",
    }
}
