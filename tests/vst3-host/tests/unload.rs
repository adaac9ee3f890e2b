//! A host may unload the plugin's module while a thread that played it lives on, and
//! that thread must still exit cleanly.
//!
//! Code of the module that runs on a host's thread leaves per-thread destructors behind
//! there, which the C library runs when the thread exits: first those of `thread_local`
//! values (while any is pending, glibc keeps the module mapped), then those of
//! `pthread_key_create` keys. The Rust standard library in the module makes one such
//! key for a thread's handle and never deletes it (rust-lang/rust#91979). A module
//! unmapped between the two would have the exiting thread jump into unmapped memory.
//!
//! The test makes that moment happen on purpose: a `thread_local` value of its own, made
//! on the thread before the module runs there, is destroyed after the module's (they run
//! last made, first destroyed), and its destructor has the test's own thread close the
//! last handle on the module then. Earlier, two host tests in parallel met it by chance,
//! about one run in sixty.

use std::sync::mpsc;

use fulcrum_vst3_host::{Ev, Plugin, bundle_path, frames, module_path};

/// On drop, asks for the module to be closed and waits until it is.
struct CloseOnExit {
    close: mpsc::Sender<()>,
    closed: mpsc::Receiver<()>,
}

impl Drop for CloseOnExit {
    fn drop(&mut self) {
        if self.close.send(()).is_ok() {
            let _ = self.closed.recv();
        }
    }
}

thread_local! {
    static EXIT: std::cell::RefCell<Option<CloseOnExit>> = const { std::cell::RefCell::new(None) };
}

#[test]
fn a_thread_that_played_an_unloaded_module_exits_cleanly() {
    let module = module_path(&bundle_path()).expect("the bundle's module");
    // SAFETY: the module is the plugin under test; this handle only keeps it loaded.
    let last_handle = unsafe { libloading::Library::new(&module) }.expect("the module loads");
    let (close, close_asked) = mpsc::channel();
    let (closed, closed_heard) = mpsc::channel();
    let host = std::thread::spawn(move || {
        EXIT.with(|e| *e.borrow_mut() = Some(CloseOnExit { close, closed: closed_heard }));
        let mut p = Plugin::load_bundle();
        let key = 57;
        let events = [
            (0, Ev::NoteOn { key, id: 1, velocity: 0.8 }),
            (frames(0.1), Ev::NoteOff { key, id: 1 }),
        ];
        let (left, _) = p.render(frames(0.2), &events);
        assert!(left.iter().any(|x| x.abs() > 1e-4), "no sound");
        // The instance is torn down and its handle on the module closed here; the test's
        // handle keeps the module loaded until the thread exits.
    });
    close_asked.recv().expect("the host thread's exit");
    drop(last_handle);
    closed.send(()).expect("the host thread waits");
    host.join().expect("the host thread");
}
