//! A minimal offline VST3 host for testing the bundled Fulcrum plugin: it loads the
//! `.vst3` bundle's module, makes the plugin's component, and renders notes and note
//! expressions block by block into a stereo output, as a host's audio thread does.
//!
//! It speaks only what a render needs: `IPluginFactory`, `IComponent`, `IAudioProcessor`
//! and an `IEventList` of its own for the events of each block. Parameters stay at their
//! defaults.

#![allow(non_snake_case)]

use std::cell::RefCell;
use std::error::Error;
use std::ffi::{CStr, c_char, c_void};
use std::mem::ManuallyDrop;
use std::path::{Path, PathBuf};
use std::ptr;

use vst3::Steinberg::Vst::BusDirections_::{kInput, kOutput};
use vst3::Steinberg::Vst::Event_::EventTypes_::{
    kNoteExpressionValueEvent, kNoteOffEvent, kNoteOnEvent,
};
use vst3::Steinberg::Vst::MediaTypes_::{kAudio, kEvent};
use vst3::Steinberg::Vst::ProcessModes_::kOffline;
use vst3::Steinberg::Vst::SymbolicSampleSizes_::kSample32;
use vst3::Steinberg::Vst::{
    AudioBusBuffers, AudioBusBuffers__type0, Event, Event__type0, IAudioProcessor,
    IAudioProcessorTrait, IComponent, IComponentTrait, IEventList, IEventListTrait,
    NoteExpressionValueEvent, NoteOffEvent, NoteOnEvent, ProcessData, ProcessSetup,
};
use vst3::Steinberg::{
    IPluginBaseTrait, IPluginFactory, IPluginFactoryTrait, PClassInfo, int32, kInvalidArgument,
    kResultOk, tresult,
};
use vst3::{Class, ComPtr, ComWrapper, Interface};

/// Sample rate of every render, Hz.
pub const FS_HZ: f64 = 48_000.0;

/// Frames per process call.
pub const BLOCK: usize = 256;

/// The VST3 note expression type ids (`Steinberg::Vst::NoteExpressionTypeIDs`).
pub mod expression_type {
    /// `kTuningTypeID`: semitones, 0.5 the note's own pitch, ±120 semitones at the ends.
    pub const TUNING: u32 = 2;
    /// `kExpressionTypeID`.
    pub const EXPRESSION: u32 = 4;
    /// `kBrightnessTypeID`.
    pub const BRIGHTNESS: u32 = 5;
}

type AnyError = Box<dyn Error>;

/// The bundle to test: `$FULCRUM_VST3`, else `target/bundled/Fulcrum.vst3` under
/// `$CARGO_TARGET_DIR` or the repository's `target/`.
pub fn bundle_path() -> PathBuf {
    if let Some(p) = std::env::var_os("FULCRUM_VST3") {
        return PathBuf::from(p);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"), PathBuf::from);
    target.join("bundled/Fulcrum.vst3")
}

/// The shared library of the VST3 bundle at `bundle`, for this platform.
pub fn module_path(bundle: &Path) -> Result<PathBuf, AnyError> {
    let name = bundle.file_stem().ok_or("the bundle has no name")?;
    Ok(bundle
        .join("Contents")
        .join(format!("{}-linux", std::env::consts::ARCH))
        .join(name)
        .with_extension("so"))
}

/// Frames in `seconds` at [`FS_HZ`].
pub fn frames(seconds: f64) -> usize {
    (seconds * FS_HZ).round() as usize
}

/// What a render plays, at a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ev {
    /// A note with its VST3 note id.
    NoteOn {
        /// MIDI key.
        key: u8,
        /// Note id.
        id: i32,
        /// Velocity, 0–1.
        velocity: f32,
    },
    /// The end of a note.
    NoteOff {
        /// MIDI key.
        key: u8,
        /// Note id.
        id: i32,
    },
    /// A note expression value event, addressed by note id alone (as VST3 has it).
    Expression {
        /// Note id.
        id: i32,
        /// One of [`expression_type`].
        type_id: u32,
        /// The normalised value, 0–1.
        value: f64,
    },
}

impl Ev {
    fn to_vst3(self, offset: usize) -> Event {
        let (kind, body) = match self {
            Self::NoteOn { key, id, velocity } => (
                kNoteOnEvent,
                Event__type0 {
                    noteOn: NoteOnEvent {
                        channel: 0,
                        pitch: i16::from(key),
                        tuning: 0.0,
                        velocity,
                        length: 0,
                        noteId: id,
                    },
                },
            ),
            Self::NoteOff { key, id } => (
                kNoteOffEvent,
                Event__type0 {
                    noteOff: NoteOffEvent {
                        channel: 0,
                        pitch: i16::from(key),
                        velocity: 0.0,
                        noteId: id,
                        tuning: 0.0,
                    },
                },
            ),
            Self::Expression { id, type_id, value } => (
                kNoteExpressionValueEvent,
                Event__type0 {
                    noteExpressionValue: NoteExpressionValueEvent {
                        typeId: type_id,
                        noteId: id,
                        value,
                    },
                },
            ),
        };
        Event {
            busIndex: 0,
            sampleOffset: offset as i32,
            ppqPosition: 0.0,
            flags: 0,
            r#type: kind as u16,
            __field0: body,
        }
    }
}

/// The events of one block, as the plugin reads them through `IEventList`.
struct EventList {
    events: RefCell<Vec<Event>>,
}

impl Class for EventList {
    type Interfaces = (IEventList,);
}

impl IEventListTrait for EventList {
    unsafe fn getEventCount(&self) -> int32 {
        self.events.borrow().len() as int32
    }

    unsafe fn getEvent(&self, index: int32, e: *mut Event) -> tresult {
        let events = self.events.borrow();
        match usize::try_from(index).ok().and_then(|i| events.get(i)) {
            Some(event) if !e.is_null() => {
                // SAFETY: the plugin passes a pointer to an `Event` to fill.
                unsafe { e.write(*event) };
                kResultOk
            }
            _ => kInvalidArgument,
        }
    }

    unsafe fn addEvent(&self, _e: *mut Event) -> tresult {
        kInvalidArgument
    }
}

/// The signature of a VST3 module's `GetPluginFactory`.
type GetFactory = unsafe extern "system" fn() -> *mut IPluginFactory;
/// The signature of a Linux VST3 module's `ModuleEntry` and `ModuleExit`.
type ModuleEntry = unsafe extern "C" fn(*mut c_void) -> bool;
type ModuleExit = unsafe extern "C" fn() -> bool;

/// One instance of the plugin, set up for 32-bit stereo at [`FS_HZ`] and active.
pub struct Plugin {
    processor: ManuallyDrop<ComPtr<IAudioProcessor>>,
    component: ManuallyDrop<ComPtr<IComponent>>,
    library: libloading::Library,
}

impl Plugin {
    /// Loads the bundle at [`bundle_path`] and makes an active instance.
    pub fn load_bundle() -> Self {
        let path = bundle_path();
        Self::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    /// Loads the bundle at `bundle` and makes an active instance.
    pub fn load(bundle: &Path) -> Result<Self, AnyError> {
        let module = module_path(bundle)?;
        // SAFETY: the module is the plugin under test, a VST3 module for this platform.
        let library = unsafe { libloading::Library::new(&module) }?;
        // SAFETY: the symbols have the types the VST3 module interface gives them, and the
        // module is entered once before its factory is asked for.
        let factory = unsafe {
            let entry = library.get::<ModuleEntry>(b"ModuleEntry\0")?;
            if !entry(ptr::null_mut()) {
                return Err("ModuleEntry failed".into());
            }
            let get = library.get::<GetFactory>(b"GetPluginFactory\0")?;
            ComPtr::from_raw(get()).ok_or("GetPluginFactory returned null")?
        };
        let component = audio_component(&factory)?;
        let processor = component.cast::<IAudioProcessor>().ok_or("no IAudioProcessor")?;
        // SAFETY: the calls of a host setting up a component for processing, in order.
        unsafe {
            check(component.initialize(ptr::null_mut()), "initialize")?;
            check(component.activateBus(kAudio as _, kOutput as _, 0, 1), "activateBus")?;
            // A synthesizer's event input: a failure here (no such bus) is not fatal.
            component.activateBus(kEvent as _, kInput as _, 0, 1);
            let mut setup = ProcessSetup {
                processMode: kOffline as _,
                symbolicSampleSize: kSample32 as _,
                maxSamplesPerBlock: BLOCK as i32,
                sampleRate: FS_HZ,
            };
            check(processor.setupProcessing(&mut setup), "setupProcessing")?;
            check(component.setActive(1), "setActive")?;
            check(processor.setProcessing(1), "setProcessing")?;
        }
        Ok(Self {
            processor: ManuallyDrop::new(processor),
            component: ManuallyDrop::new(component),
            library,
        })
    }

    /// Renders `len` stereo frames, each `(frame, event)` of `events` sent in the block
    /// that holds its frame at its offset there.
    pub fn render(&mut self, len: usize, events: &[(usize, Ev)]) -> (Vec<f32>, Vec<f32>) {
        let (mut left, mut right) = (vec![0.0f32; len], vec![0.0f32; len]);
        let list = ComWrapper::new(EventList { events: RefCell::new(Vec::new()) });
        let list_ptr = list.to_com_ptr::<IEventList>().expect("an IEventList");
        let mut start = 0;
        while start < len {
            let n = BLOCK.min(len - start);
            *list.events.borrow_mut() = events
                .iter()
                .filter(|(at, _)| (start..start + n).contains(at))
                .map(|(at, e)| e.to_vst3(at - start))
                .collect();
            let mut channels = [left[start..].as_mut_ptr(), right[start..].as_mut_ptr()];
            let mut output = AudioBusBuffers {
                numChannels: 2,
                silenceFlags: 0,
                __field0: AudioBusBuffers__type0 { channelBuffers32: channels.as_mut_ptr() },
            };
            let mut data = ProcessData {
                processMode: kOffline as _,
                symbolicSampleSize: kSample32 as _,
                numSamples: n as i32,
                numInputs: 0,
                numOutputs: 1,
                inputs: ptr::null_mut(),
                outputs: &mut output,
                inputParameterChanges: ptr::null_mut(),
                outputParameterChanges: ptr::null_mut(),
                inputEvents: list_ptr.as_ptr(),
                outputEvents: ptr::null_mut(),
                processContext: ptr::null_mut(),
            };
            // SAFETY: the buffers hold `n` frames from `start` and outlive the call.
            let result = unsafe { self.processor.process(&mut data) };
            assert_eq!(result, kResultOk, "process at frame {start}");
            start += n;
        }
        (left, right)
    }
}

impl Drop for Plugin {
    fn drop(&mut self) {
        // SAFETY: the calls of a host tearing a component down, in order: the objects are
        // released before the module is left, and neither is used after.
        unsafe {
            self.processor.setProcessing(0);
            self.component.setActive(0);
            self.component.terminate();
            ManuallyDrop::drop(&mut self.processor);
            ManuallyDrop::drop(&mut self.component);
            if let Ok(exit) = self.library.get::<ModuleExit>(b"ModuleExit\0") {
                exit();
            }
        }
    }
}

fn check(result: tresult, what: &str) -> Result<(), AnyError> {
    if result == kResultOk { Ok(()) } else { Err(format!("{what} returned {result}").into()) }
}

/// The factory's audio effect class (category "Audio Module Class"), made as an
/// `IComponent`.
fn audio_component(factory: &ComPtr<IPluginFactory>) -> Result<ComPtr<IComponent>, AnyError> {
    // SAFETY: the factory's class list is read within its count, and the instance is made
    // with the IID of the interface asked for.
    unsafe {
        for i in 0..factory.countClasses() {
            let mut info: PClassInfo = std::mem::zeroed();
            check(factory.getClassInfo(i, &mut info), "getClassInfo")?;
            let category = CStr::from_ptr(info.category.as_ptr()).to_string_lossy();
            if category != "Audio Module Class" {
                continue;
            }
            let mut obj: *mut c_void = ptr::null_mut();
            let iid = IComponent::IID.as_ptr() as *const c_char;
            check(factory.createInstance(info.cid.as_ptr(), iid, &mut obj), "createInstance")?;
            return ComPtr::from_raw(obj as *mut IComponent).ok_or_else(|| "null component".into());
        }
    }
    Err("no audio module class in the factory".into())
}
