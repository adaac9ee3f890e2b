//! What nice-plug's standalone wrapper reports through `tracing`, read by the app.
//!
//! The wrapper writes its errors to a `tracing` logger, and this build of nice-plug installs
//! none, so they went nowhere. Worse, when the editor's window cannot be created the wrapper
//! logs "No GUI available…" and then sleeps until SIGINT, and only after that returns the
//! window's error (and logs it). [`WrapperLog`] is the process's `tracing` subscriber: it
//! prints the wrapper's and the windowing library's errors to stderr, and when the window
//! has failed it raises SIGINT, so that the wrapper stops its audio, returns, and its error
//! can be told and acted on (`main.rs`).
//!
//! Only nice-plug's errors and the wrapper's notices (all from the main thread), and the
//! window library's errors and warnings (from the window's thread) reach the subscriber:
//! every other call site (the debug warnings of the parameter smoothers and of the wrapper
//! on the audio thread among them) is registered as never wanted and costs nothing.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;
use tracing_core::field::{Field, Visit};
use tracing_core::span::{Attributes, Id, Record};
use tracing_core::subscriber::Interest;
use tracing_core::{Event, Level, LevelFilter, Metadata, Subscriber};

/// The wrapper's module, whose target all of its own messages carry.
const WRAPPER_TARGET: &str = "nice_plug::wrapper::standalone";
/// The notice the wrapper logs when it spawned no editor window and will sleep for ever.
const NO_WINDOW_NOTICE: &str = "No GUI available";
/// What the wrapper puts before the error its run returned (the window's, here).
const FAILED_EDITOR_PREFIX: &str = "Failed to open editor: ";
/// Its message when it could not take SIGINT (then SIGINT would kill the app).
const NO_SIGNAL_HANDLER_PREFIX: &str = "Error setting close signal callback";
/// How long the wrapper may take to stop after SIGINT before the app gives up on it.
const STOP_TIMEOUT: Duration = Duration::from_secs(10);

/// What the log told about the editor's window.
#[derive(Default)]
struct WindowReport {
    /// The wrapper spawned no window and went to sleep.
    failed: AtomicBool,
    /// The wrapper could not install its SIGINT handler.
    no_signal_handler: AtomicBool,
    /// The window's error, as the wrapper returned it.
    error: Mutex<Option<String>>,
}

/// The app's `tracing` subscriber (see the module's documentation).
#[derive(Clone)]
pub struct WrapperLog {
    report: Arc<WindowReport>,
}

impl WrapperLog {
    /// Makes the subscriber the process's logger and returns a handle to what it saw.
    /// Fails if a logger was already installed.
    pub fn install() -> Result<Self, String> {
        let log = Self { report: Arc::default() };
        tracing_core::dispatcher::set_global_default(tracing_core::Dispatch::new(log.clone()))
            .map_err(|e| format!("cannot install the logger: {e}"))?;
        Ok(log)
    }

    /// The error with which the editor's window failed, if it did: `Some` once the wrapper
    /// has given up on the window and returned.
    pub fn window_error(&self) -> Option<String> {
        if !self.report.failed.load(Ordering::SeqCst) {
            return None;
        }
        let error = self.report.error.lock().unwrap_or_else(PoisonError::into_inner);
        Some(error.clone().unwrap_or_else(|| "no error was given".to_owned()))
    }

    /// The wrapper sleeps from now on: wake it, so that it returns the window's error.
    fn window_failed(&self) {
        self.report.failed.store(true, Ordering::SeqCst);
        if self.report.no_signal_handler.load(Ordering::SeqCst) {
            fail_now("the editor's window could not be opened (its error is unknown)");
        }
        if let Err(e) = stop_the_wrapper() {
            fail_now(&format!(
                "the editor's window could not be opened, and the app cannot stop: {e}"
            ));
        }
        // The wrapper stops within milliseconds; should its audio thread not end, the app
        // still does not sit there without a window.
        std::thread::spawn(|| {
            std::thread::sleep(STOP_TIMEOUT);
            fail_now("the editor's window could not be opened, and the app did not stop");
        });
    }
}

/// Says `message` on stderr and ends the app with status 1.
pub fn fail_now(message: &str) -> ! {
    eprintln!("fulcrum-standalone: {message}");
    std::process::exit(1)
}

/// Sends the app SIGINT, which the wrapper takes as the request to close.
#[cfg(unix)]
fn stop_the_wrapper() -> Result<(), String> {
    nix::sys::signal::raise(nix::sys::signal::Signal::SIGINT).map_err(|e| e.to_string())
}

/// Without SIGINT there is no way to wake the wrapper.
#[cfg(not(unix))]
fn stop_the_wrapper() -> Result<(), String> {
    Err("no signal to stop it on this platform".to_owned())
}

/// Whether events of the call site `metadata` are read at all.
fn wanted(metadata: &Metadata<'_>) -> bool {
    let target = metadata.target();
    let level = *metadata.level();
    if target.starts_with(WRAPPER_TARGET) {
        // Not its warnings: some come from the audio callback (debug assertions on every
        // latency change among them), and none is about the window.
        level == Level::ERROR || level == Level::INFO
    } else if target.starts_with("baseview") || target.starts_with("egui_baseview") {
        level <= Level::WARN
    } else {
        level == Level::ERROR && target.starts_with("nice_plug")
    }
}

/// Collects an event's message.
#[derive(Default)]
struct Message(String);

impl Visit for Message {
    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        use std::fmt::Write as _;
        if field.name() == "message" {
            let _ = write!(self.0, "{value:?}");
        } else {
            let _ = write!(self.0, " {}={value:?}", field.name());
        }
    }
}

impl Subscriber for WrapperLog {
    fn register_callsite(&self, metadata: &'static Metadata<'static>) -> Interest {
        if wanted(metadata) { Interest::always() } else { Interest::never() }
    }

    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        wanted(metadata)
    }

    fn max_level_hint(&self) -> Option<LevelFilter> {
        Some(LevelFilter::INFO)
    }

    fn new_span(&self, _span: &Attributes<'_>) -> Id {
        Id::from_u64(1)
    }

    fn record(&self, _span: &Id, _values: &Record<'_>) {}

    fn record_follows_from(&self, _span: &Id, _follows: &Id) {}

    fn event(&self, event: &Event<'_>) {
        // An error reported from an audio callback must not abort a build that checks them
        // for allocations: such an error ends the sound anyway.
        nice_plug::util::permit_alloc(|| {
            let mut message = Message::default();
            event.record(&mut message);
            let message = message.0;
            let metadata = event.metadata();
            let from_wrapper = metadata.target().starts_with(WRAPPER_TARGET);
            if from_wrapper && message.starts_with(NO_WINDOW_NOTICE) {
                self.window_failed();
                return;
            }
            if from_wrapper && message.starts_with(NO_SIGNAL_HANDLER_PREFIX) {
                self.report.no_signal_handler.store(true, Ordering::SeqCst);
            }
            if from_wrapper
                && self.report.failed.load(Ordering::SeqCst)
                && let Some(error) = message.strip_prefix(FAILED_EDITOR_PREFIX)
            {
                // `main` tells it, with what it does about it.
                *self.report.error.lock().unwrap_or_else(PoisonError::into_inner) =
                    Some(error.to_owned());
                return;
            }
            if *metadata.level() <= Level::WARN {
                let _ = writeln!(std::io::stderr(), "fulcrum-standalone: {message}");
            }
        });
    }

    fn enter(&self, _span: &Id) {}

    fn exit(&self, _span: &Id) {}
}
