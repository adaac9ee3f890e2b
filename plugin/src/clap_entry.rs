//! The CLAP entry point: nice-plug's CLAP wrapper behind a filter that drops the
//! modulations the plugin does not offer.
//!
//! The plugin tells the host which parameters may be modulated per note (CLAP's
//! `CLAP_PARAM_IS_MODULATABLE_PER_NOTE_ID`, the table's per-note rows). nice-plug 0.4
//! turns a modulation addressed to a note into a per-note one only for those; any other
//! modulation addressed to a note, a key or a channel it applies to the parameter as a
//! whole, so that one note's modulation would move every note. This entry point hands the
//! host nice-plug's own plugin with two of its functions wrapped, `process` and the
//! parameters' `flush`: both see the host's events through a view in which such a
//! modulation is replaced by an event nice-plug ignores. Everything else passes
//! unchanged, and a modulation of the whole parameter (note id, key and channel all −1)
//! is applied as before.
//!
//! The view allocates nothing: it answers the host's list index by index, so the audio
//! path stays free of allocation.

use std::cell::Cell;
use std::ffi::{CStr, c_char, c_void};
use std::sync::{Arc, OnceLock};

use clap_sys::entry::clap_plugin_entry;
use clap_sys::events::{
    CLAP_CORE_EVENT_SPACE_ID, CLAP_EVENT_PARAM_MOD, clap_event_header, clap_event_param_mod,
    clap_input_events, clap_output_events,
};
use clap_sys::ext::params::{
    CLAP_EXT_PARAMS, CLAP_PARAM_IS_MODULATABLE_PER_NOTE_ID, clap_param_info, clap_plugin_params,
};
use clap_sys::factory::plugin_factory::{CLAP_PLUGIN_FACTORY_ID, clap_plugin_factory};
use clap_sys::host::clap_host;
use clap_sys::id::clap_id;
use clap_sys::plugin::{clap_plugin, clap_plugin_descriptor};
use clap_sys::process::{CLAP_PROCESS_ERROR, clap_process, clap_process_status};
use clap_sys::version::CLAP_VERSION;
use nice_plug::wrapper::clap::{PluginDescriptor, Wrapper};
use nice_plug::wrapper::setup_logger;

use crate::Fulcrum;

/// The CLAP entry point of the bundle.
#[unsafe(no_mangle)]
#[used]
#[allow(non_upper_case_globals)]
pub static clap_entry: clap_plugin_entry = clap_plugin_entry {
    clap_version: CLAP_VERSION,
    init: Some(init),
    deinit: Some(deinit),
    get_factory: Some(get_factory),
};

static FACTORY: clap_plugin_factory = clap_plugin_factory {
    get_plugin_count: Some(plugin_count),
    get_plugin_descriptor: Some(plugin_descriptor),
    create_plugin: Some(create_plugin),
};

fn descriptor() -> &'static PluginDescriptor {
    static DESCRIPTOR: OnceLock<PluginDescriptor> = OnceLock::new();
    DESCRIPTOR.get_or_init(PluginDescriptor::for_plugin::<Fulcrum>)
}

extern "C" fn init(_plugin_path: *const c_char) -> bool {
    setup_logger::<Fulcrum>();
    true
}

extern "C" fn deinit() {}

extern "C" fn get_factory(factory_id: *const c_char) -> *const c_void {
    // SAFETY: a non-null id is a C string (the CLAP entry's contract).
    if !factory_id.is_null() && unsafe { CStr::from_ptr(factory_id) } == CLAP_PLUGIN_FACTORY_ID {
        (&raw const FACTORY).cast()
    } else {
        std::ptr::null()
    }
}

unsafe extern "C" fn plugin_count(_factory: *const clap_plugin_factory) -> u32 {
    1
}

unsafe extern "C" fn plugin_descriptor(
    _factory: *const clap_plugin_factory,
    index: u32,
) -> *const clap_plugin_descriptor {
    if index == 0 { descriptor().clap_plugin_descriptor() } else { std::ptr::null() }
}

/// What the wrapped functions call on, read from the first plugin made (they are the
/// same for every instance: nice-plug's functions for this plugin type, and the ids of
/// this plugin's parameters).
struct Inner {
    process: unsafe extern "C" fn(*const clap_plugin, *const clap_process) -> clap_process_status,
    get_extension: unsafe extern "C" fn(*const clap_plugin, *const c_char) -> *const c_void,
    flush: unsafe extern "C" fn(
        *const clap_plugin,
        *const clap_input_events,
        *const clap_output_events,
    ),
    /// nice-plug's parameter extension with `flush` wrapped.
    params: clap_plugin_params,
    /// The parameters that may be modulated per note, sorted.
    per_note: Vec<clap_id>,
}

static INNER: OnceLock<Inner> = OnceLock::new();

impl Inner {
    /// Reads nice-plug's functions and the per-note parameters off a plugin it made.
    ///
    /// # Safety
    ///
    /// `plugin` is a plugin nice-plug's wrapper has just made.
    unsafe fn read(plugin: *const clap_plugin) -> Option<Self> {
        // SAFETY: the plugin and its parameter extension are nice-plug's, valid while the
        // plugin lives; the parameter queries need no activation.
        unsafe {
            let process = (*plugin).process?;
            let get_extension = (*plugin).get_extension?;
            let params = get_extension(plugin, CLAP_EXT_PARAMS.as_ptr())
                .cast::<clap_plugin_params>()
                .as_ref()?;
            let (count, get_info, flush) = (params.count?, params.get_info?, params.flush?);
            let mut per_note = Vec::new();
            for index in 0..count(plugin) {
                let mut info: clap_param_info = std::mem::zeroed();
                if get_info(plugin, index, &mut info)
                    && info.flags & CLAP_PARAM_IS_MODULATABLE_PER_NOTE_ID != 0
                {
                    per_note.push(info.id);
                }
            }
            per_note.sort_unstable();
            Some(Self {
                process,
                get_extension,
                flush,
                params: clap_plugin_params { flush: Some(params_flush), ..*params },
                per_note,
            })
        }
    }

    /// Whether nice-plug would apply this event as something the plugin does not offer:
    /// a modulation addressed to part of the notes that is not a per-note modulation of
    /// a per-note parameter.
    ///
    /// # Safety
    ///
    /// `event` points to a valid event.
    unsafe fn drops(&self, event: *const clap_event_header) -> bool {
        // SAFETY: the header is valid, and its type says what the event is.
        unsafe {
            if (*event).space_id != CLAP_CORE_EVENT_SPACE_ID
                || (*event).type_ != CLAP_EVENT_PARAM_MOD
            {
                return false;
            }
            let modulation = &*event.cast::<clap_event_param_mod>();
            let addressed =
                modulation.note_id != -1 || modulation.key != -1 || modulation.channel != -1;
            let per_note = modulation.note_id != -1
                && self.per_note.binary_search(&modulation.param_id).is_ok();
            addressed && !per_note
        }
    }
}

unsafe extern "C" fn create_plugin(
    _factory: *const clap_plugin_factory,
    host: *const clap_host,
    plugin_id: *const c_char,
) -> *const clap_plugin {
    // SAFETY: a non-null id is a C string (the factory's contract).
    if plugin_id.is_null() || unsafe { CStr::from_ptr(plugin_id) } != descriptor().clap_id() {
        return std::ptr::null();
    }
    // SAFETY: the host is valid (the factory's contract). nice-plug's plugin lives until
    // the host destroys it (its `destroy` takes this reference back); nothing else borrows
    // its plugin struct before the host has it, so two of its function pointers may be
    // replaced.
    unsafe {
        let wrapper = Arc::into_raw(Wrapper::<Fulcrum>::new(host));
        let plugin = (*wrapper).clap_plugin.as_ptr();
        if INNER.get().is_none() {
            match Inner::read(plugin) {
                Some(inner) => {
                    let _ = INNER.set(inner);
                }
                None => {
                    if let Some(destroy) = (*plugin).destroy {
                        destroy(plugin);
                    }
                    return std::ptr::null();
                }
            }
        }
        (*plugin).process = Some(process);
        (*plugin).get_extension = Some(get_extension);
        plugin
    }
}

unsafe extern "C" fn get_extension(plugin: *const clap_plugin, id: *const c_char) -> *const c_void {
    let Some(inner) = INNER.get() else { return std::ptr::null() };
    // SAFETY: a non-null id is a C string; the rest is nice-plug's, called as the host would.
    unsafe {
        if !id.is_null() && CStr::from_ptr(id) == CLAP_EXT_PARAMS {
            return (&raw const inner.params).cast();
        }
        (inner.get_extension)(plugin, id)
    }
}

unsafe extern "C" fn process(
    plugin: *const clap_plugin,
    process: *const clap_process,
) -> clap_process_status {
    let Some(inner) = INNER.get() else { return CLAP_PROCESS_ERROR };
    // SAFETY: the host's process struct and its event list are valid for this call; the
    // view and the copy that points to it outlive nice-plug's use of them.
    unsafe {
        if process.is_null() || (*process).in_events.is_null() {
            return (inner.process)(plugin, process);
        }
        let view = View::new(inner, (*process).in_events);
        let events = view.list();
        let filtered = clap_process { in_events: &events, ..*process };
        (inner.process)(plugin, &filtered)
    }
}

unsafe extern "C" fn params_flush(
    plugin: *const clap_plugin,
    in_: *const clap_input_events,
    out: *const clap_output_events,
) {
    let Some(inner) = INNER.get() else { return };
    // SAFETY: as in `process`.
    unsafe {
        if in_.is_null() {
            return (inner.flush)(plugin, in_, out);
        }
        let view = View::new(inner, in_);
        let events = view.list();
        (inner.flush)(plugin, &events, out);
    }
}

/// The host's event list with every dropped event replaced by one from outside CLAP's core
/// event space, which nice-plug passes over. The replacement keeps the event's time, so
/// the order of the list and the blocks nice-plug splits at stay the same.
struct View<'a> {
    inner: &'a Inner,
    host: *const clap_input_events,
    replacement: Cell<clap_event_header>,
}

impl<'a> View<'a> {
    fn new(inner: &'a Inner, host: *const clap_input_events) -> Self {
        let replacement = clap_event_header {
            size: size_of::<clap_event_header>() as u32,
            time: 0,
            space_id: u16::MAX,
            type_: 0,
            flags: 0,
        };
        Self { inner, host, replacement: Cell::new(replacement) }
    }

    /// The list nice-plug reads; valid while `self` is.
    fn list(&self) -> clap_input_events {
        clap_input_events {
            ctx: std::ptr::from_ref(self).cast_mut().cast(),
            size: Some(view_size),
            get: Some(view_get),
        }
    }
}

unsafe extern "C" fn view_size(list: *const clap_input_events) -> u32 {
    // SAFETY: `list` is one made by `View::list`, whose view outlives it.
    unsafe {
        let view = &*(*list).ctx.cast::<View>();
        match (*view.host).size {
            Some(size) => size(view.host),
            None => 0,
        }
    }
}

unsafe extern "C" fn view_get(
    list: *const clap_input_events,
    index: u32,
) -> *const clap_event_header {
    // SAFETY: as in `view_size`; the host's events are valid for the call.
    unsafe {
        let view = &*(*list).ctx.cast::<View>();
        let Some(get) = (*view.host).get else { return std::ptr::null() };
        let event = get(view.host, index);
        if event.is_null() || !view.inner.drops(event) {
            return event;
        }
        view.replacement.set(clap_event_header { time: (*event).time, ..view.replacement.get() });
        view.replacement.as_ptr()
    }
}
