//! The built-in behaviour plugins, added to every [`SimulationBuilder`](crate::sim::SimulationBuilder).

/// Add every built-in plugin to `app`.
pub fn add_builtin_plugins(app: &mut bevy_app::App) {
    app.add_plugins((
        crate::field::FieldPlugin,
        crate::trails::TrailsPlugin,
        crate::planes::PlanesPlugin,
        crate::mesh::MeshPlugin,
        crate::fe::FePlugin,
        crate::bodies::BodiesPlugin,
        crate::report::ReportPlugin,
    ));
}
