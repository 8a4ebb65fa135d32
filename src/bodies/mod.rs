//! Agent bodies and the performative ornament (after Snooks' behavioural formation): bodies
//! placed on a shell from its stress grow tentacles whose tips seek, meet and lock with the tips
//! of neighbouring bodies; the locked lines form the [`OrnamentNetwork`], built as carbon-fibre
//! ribs and re-analysed with the shell.

pub mod network;

pub use network::OrnamentNetwork;
