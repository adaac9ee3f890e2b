//! `cargo xtask bundle fulcrum-plugin [--release]` builds the plugin and writes
//! `target/bundled/Fulcrum.clap` and `target/bundled/Fulcrum.vst3/`.

fn main() -> nice_plug_xtask::Result<()> {
    nice_plug_xtask::main()
}
