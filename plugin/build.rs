//! Links the plugin's shared library (the CLAP and VST3 bundles' module) so that it stays
//! mapped once loaded, even after a host closes its last handle on it.
//!
//! Code of the module that runs on a host's thread leaves destructors for that thread
//! behind: the Rust standard library makes a `pthread_key_create` key for a thread's
//! handle and never deletes it (rust-lang/rust#91979), and the C library calls its
//! destructor when the thread exits. A host that unloads the plugin and later ends a
//! thread that played it (its audio threads, a scanner's worker) would have that thread
//! jump into unmapped memory. `-z nodelete` makes `dlclose` leave the module mapped;
//! `tests/vst3-host/tests/unload.rs` unloads it at that moment on purpose.

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo::rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
