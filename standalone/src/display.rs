//! The X display, held open for the app's life.
//!
//! An X server resets when its last client disconnects (Xvfb, and Xorg started without a
//! session, do unless run with `-noreset`), and closes the connections that arrive while it
//! resets without a word: a client connecting just then gets no reply, and Xlib's
//! `XOpenDisplay` fails. The editor's window library connects from its own thread, once,
//! at the moment the window is made; under a headless X server whose other clients come
//! and go (a test polling for the window, a previous app just quit) and on a loaded
//! machine, that connection fell into a reset in 6 of 100 starts, and the window was not
//! made (RELIABILITY.md). So the app connects first, retrying a connection that a
//! reset closed, and keeps that connection until it exits: while it is open the server has
//! a client and does not reset, and the window's own connections are accepted.

use std::thread::sleep;
use std::time::{Duration, Instant};
use x11rb::errors::ConnectError;
use x11rb::rust_connection::RustConnection;

/// How long to keep trying to reach the server (a reset is soon over; a server that is not
/// there at all costs this delay once per start).
const CONNECT_PATIENCE: Duration = Duration::from_secs(5);
/// The pause between two tries.
const RETRY_PAUSE: Duration = Duration::from_millis(100);

/// An open connection to the X display; dropping it closes the connection.
pub struct HeldDisplay {
    _connection: RustConnection,
}

/// Connects to the display named by `DISPLAY`, retrying for [`CONNECT_PATIENCE`].
///
/// Fails at once if `DISPLAY` names no display (unset, or not a display name), else with
/// the last error once the patience is spent. A failure is not fatal for the caller: the
/// window library then tries for itself and its error is told.
pub fn hold() -> Result<HeldDisplay, ConnectError> {
    let start = Instant::now();
    loop {
        match x11rb::connect(None) {
            Ok((connection, _screen)) => {
                return Ok(HeldDisplay { _connection: connection });
            }
            Err(e @ ConnectError::DisplayParsingError(_)) => return Err(e),
            Err(e) if start.elapsed() >= CONNECT_PATIENCE => return Err(e),
            Err(_) => sleep(RETRY_PAUSE),
        }
    }
}
