//! The audio side of the editor's data path (the scope ring, the keyboard ring, the
//! meters) neither allocates nor waits, with the editor closed and with it open.

#[path = "../../core/tests/common/alloc.rs"]
mod alloc;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Barrier};

use alloc::{allocations, assert_counting};
use fulcrum_core::engine::{Engine, Event};
use fulcrum_core::voice::Patch;
use fulcrum_plugin::monitor::{self, KeyEvent, KeyReader, Meters, SCOPE_CAPACITY, ScopeWriter};

const FS_HZ: f64 = 48_000.0;
const BLOCK: usize = 256;

/// What the plugin does per block: keys from the editor, the engine (observed or
/// not), the meters. Returns the allocations the calling thread made.
fn blocks(
    engine: &mut Engine,
    keys: &mut KeyReader,
    scope: &mut ScopeWriter,
    meters: &Meters,
    observe: bool,
    n: usize,
) -> usize {
    let mut out = [0.0f32; BLOCK];
    let before = allocations();
    for _ in 0..n {
        while let Some(k) = keys.pop() {
            engine.handle(match k {
                KeyEvent::On(key, v) => Event::NoteOn { key, velocity: f64::from(v) },
                KeyEvent::Off(key) => Event::NoteOff { key },
            });
        }
        if observe {
            engine.process_observed(&mut out, scope);
        } else {
            engine.process(&mut out);
        }
        meters.record(&out, engine.active_voices(), FS_HZ as f32);
    }
    allocations() - before
}

#[test]
fn with_the_editor_closed_the_audio_path_does_not_allocate() {
    assert_counting();
    let (mut scope, mut keys, link) = monitor::link();
    let mut engine = Engine::new(Patch::default(), FS_HZ).unwrap();
    engine.handle(Event::NoteOn { key: 57, velocity: 0.9 });
    // No one reads the scope: the ring fills, then drops.
    let n = blocks(&mut engine, &mut keys, &mut scope, &link.meters, true, 400);
    assert_eq!(n, 0, "allocations on the audio thread");
    assert!(scope.dropped() > 0, "a full ring drops frames instead of waiting");
    assert!(link.meters.peak.load(Ordering::Relaxed) > 0.0);
    let n = blocks(&mut engine, &mut keys, &mut scope, &link.meters, false, 100);
    assert_eq!(n, 0);
}

#[test]
fn with_the_editor_open_the_audio_path_neither_allocates_nor_waits() {
    assert_counting();
    let (mut scope, mut keys, link) = monitor::link();
    let mut engine = Engine::new(Patch::default(), FS_HZ).unwrap();
    let done = Arc::new(AtomicBool::new(false));
    let rounds = Arc::new(AtomicUsize::new(0));
    let started = Arc::new(Barrier::new(2));
    // The editor: plays keys and reads the scope as fast as it can.
    let editor = {
        let (link, done, rounds, started) =
            (link.clone(), done.clone(), rounds.clone(), started.clone());
        std::thread::spawn(move || {
            let mut read = 0usize;
            let mut sent = 0usize;
            started.wait();
            let mut i = 0u8;
            while !done.load(Ordering::Relaxed) {
                let key = 48 + i % 24;
                sent += usize::from(link.send_key(KeyEvent::On(key, 0.8)));
                read += link.drain_scope(|_| {});
                sent += usize::from(link.send_key(KeyEvent::Off(key)));
                i = i.wrapping_add(1);
                rounds.fetch_add(1, Ordering::Relaxed);
                std::thread::yield_now();
            }
            read += link.drain_scope(|_| {});
            (read, sent)
        })
    };
    started.wait();
    // At least 600 blocks, and on until the editor has had 100 rounds (however the two
    // threads are scheduled).
    let mut n = 0;
    let mut run = 0;
    while run < 600 || rounds.load(Ordering::Relaxed) < 100 {
        n += blocks(&mut engine, &mut keys, &mut scope, &link.meters, true, 50);
        run += 50;
    }
    done.store(true, Ordering::Relaxed);
    let (read, sent) = editor.join().unwrap();
    assert_eq!(n, 0, "allocations on the audio thread");
    assert!(read > 0 && sent > 0, "the editor read {read} frames and sent {sent} keys");

    // The editor holds both of its locks for the whole run: the audio side, which never
    // takes them, runs on regardless.
    let scope_lock = link.scope.lock().unwrap();
    let keys_lock = link.keys.lock().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|s| {
        s.spawn(|| {
            let n = blocks(
                &mut engine,
                &mut keys,
                &mut scope,
                &link.meters,
                true,
                2 * SCOPE_CAPACITY / BLOCK,
            );
            tx.send(n).unwrap();
        });
        let n = rx.recv_timeout(std::time::Duration::from_secs(60)).expect("the audio side waited");
        assert_eq!(n, 0);
    });
    drop((scope_lock, keys_lock));
}
