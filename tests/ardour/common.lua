-- Shared by the DAW test's session scripts (loaded with dofile).
local common = {}

common.rate = 48000

function common.fail(msg)
  io.stderr:write(msg .. "\n")
  io.stderr:flush()
  os.exit(1)
end

-- Exports the first `seconds` of the session, faster than real time, to OUT_DIR/NAME.wav
-- with the preset "Fulcrum test" (export/fulcrum-test.preset, which daw-tests.sh puts in
-- Ardour's configuration: 32-bit float WAV at the session's rate), then ends the process.
--
-- Ardour 7.3 aborts now and then ("double free or corruption", about one run in five
-- here) when it destroys the export object, whether the script releases it or the
-- interpreter does at exit (seen in ~PortExportChannel, from ExportProfileManager's
-- destructor). So the object is never destroyed: once the file is written, the engine
-- stops and the process exits at once. The session has been saved before, if at all.
function common.export_and_exit(name, out_dir, seconds)
  local e = Session:simple_export()
  e:set_name(name)
  e:set_folder(out_dir)
  e:set_range(0, math.floor(seconds * common.rate))
  e:set_preset("2f9d7c41-8b3e-4a6d-b5c0-7e1a9d3f6b28")
  if not e:check_outputs() then common.fail("nothing to export") end
  if not e:run_export() then common.fail("the export of " .. name .. " failed") end
  print("exported " .. name)
  io.stdout:flush()
  Session:engine():stop(false)
  os.exit(0)
end

return common
