-- Ardour session script (ardour7-lua, "None (Dummy)" backend), step 1 of the DAW test:
-- a new session with Fulcrum (VST3) on a MIDI track, vibrato and jitter off (so that the
-- pitch of every moment can be checked), one note played live from Ardour's virtual
-- keyboard and recorded, the session saved, and the take exported as the live session
-- renders it.
--
-- Arguments: SESSION_DIR OUT_DIR SCRIPT_DIR. Writes OUT_DIR/live.wav and OUT_DIR/note.txt
-- (the recorded note's key, start and end in seconds on the session's timeline).
local session_dir, out_dir, script_dir = arg[1], arg[2], arg[3]
assert(session_dir and out_dir and script_dir, "usage: record.lua SESSION_DIR OUT_DIR SCRIPT_DIR")
local common = dofile(script_dir .. "/common.lua")
local fail, rate = common.fail, common.rate
local key = 57 -- A3, 220 Hz

-- A MIDI track with Fulcrum, vibrato and jitter off (by name, in plain units).
local function add_track()
  local info = ARDOUR.LuaAPI.new_plugin_info("Fulcrum", ARDOUR.PluginType.VST3)
  if info:isnil() then fail("Ardour does not know Fulcrum.vst3 (not scanned?)") end
  local track = Session:new_midi_track(
    ARDOUR.ChanCount(ARDOUR.DataType("midi"), 1), ARDOUR.ChanCount(ARDOUR.DataType("audio"), 2),
    true, info, nil, nil, 1, "Voice", ARDOUR.PresentationInfo.max_order,
    ARDOUR.TrackMode.Normal, true):front()
  local insert = track:nth_plugin(0)
  if insert:isnil() or insert:to_insert():plugin(0):name() ~= "Fulcrum" then
    fail("the track has no Fulcrum")
  end
  local plugin = insert:to_insert():plugin(0)
  local function set(label, value)
    for i = 0, plugin:parameter_count() - 1 do
      if plugin:parameter_label(i) == label then
        if not ARDOUR.LuaAPI.set_processor_param(insert, i, value) then
          fail("cannot set " .. label)
        end
        return
      end
    end
    fail("Fulcrum has no parameter " .. label)
  end
  set("Vibrato depth", 0)
  set("Jitter", 0)
  return track
end

-- Plays the note from the virtual keyboard into the track, recording.
local function record(track)
  if Session:engine():connect("x-virtual-keyboard", track:input():nth(0):name()) ~= 0 then
    fail("cannot connect the virtual keyboard")
  end
  local keyboard = Session:engine():get_port_by_name("x-virtual-keyboard"):to_asyncmidiport()
  local function send(status, data1, data2)
    local parser = ARDOUR.RawMidiParser()
    parser:process_byte(status)
    parser:process_byte(data1)
    assert(parser:process_byte(data2))
    keyboard:write(parser:midi_buffer(), parser:buffer_size(), 0)
  end
  track:rec_enable_control():set_value(1, PBD.GroupControlDisposition.NoGroup)
  Session:maybe_enable_record(false)
  Session:request_roll(ARDOUR.TransportRequestSource.TRS_UI)
  sleep(1.0)
  if not Session:actively_recording() then fail("the session does not record") end
  send(0x90, key, 100)
  sleep(1.5)
  send(0x80, key, 0)
  sleep(2.0)
  Session:request_stop(false, false, ARDOUR.TransportRequestSource.TRS_UI)
  sleep(1.0)
  track:rec_enable_control():set_value(0, PBD.GroupControlDisposition.NoGroup)
end

-- The recorded note: key, start and end on the timeline, s. (Its times are in beats from
-- the start of the region's source.)
local function recorded_note(track)
  local function ticks(beats)
    local b, t = beats:str():match("^(%d+):(%d+)$")
    return tonumber(b) * Temporal.ticks_per_beat + tonumber(t)
  end
  local notes, region = {}, nil
  for r in track:playlist():region_list():iter() do
    region = r
    for n in ARDOUR.LuaAPI.note_list(r:to_midiregion():model()):iter() do
      notes[#notes + 1] = n
    end
  end
  if #notes ~= 1 then fail(#notes .. " notes recorded, not 1") end
  local note = notes[1]
  local origin = ticks(region:position():beats() - region:start():beats())
  local function seconds(beats)
    return Temporal.timepos_t.from_ticks(origin + ticks(beats)):samples() / rate
  end
  return note:note(), seconds(note:time()), seconds(note:time() + note:length())
end

if not create_session(session_dir, "fulcrum", rate) then fail("cannot create the session") end
-- Every reference to the session's objects lives in these calls, and is collected before
-- the session closes (Ardour reads freed memory if one outlives it).
local got_key, on_s, off_s
do
  local track = add_track()
  record(track)
  got_key, on_s, off_s = recorded_note(track)
end
collectgarbage()
local f = assert(io.open(out_dir .. "/note.txt", "w"))
f:write(string.format("%d %.6f %.6f\n", got_key, on_s, off_s))
f:close()
print(string.format("recorded: key %d from %.3f s to %.3f s", got_key, on_s, off_s))

if Session:save_state("", false, false, false, false, false) ~= 0 then fail("cannot save") end
common.export_and_exit("live", out_dir, 5.0)
