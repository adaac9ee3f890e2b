-- Shared by the DAW test's session scripts (loaded with dofile).
local common = {}

common.rate = 48000

function common.fail(msg)
  io.stderr:write(msg .. "\n")
  os.exit(1)
end

-- Exports the first `seconds` of the session, faster than real time, to OUT_DIR/NAME.wav
-- (preset "WAV @ session-rate": 16-bit WAV at the session's rate).
function common.export(name, out_dir, seconds)
  local e = Session:simple_export()
  e:set_name(name)
  e:set_folder(out_dir)
  e:set_range(0, math.floor(seconds * common.rate))
  e:set_preset("75969a1c-3133-4694-864b-a1fa50e43348")
  if not e:check_outputs() then common.fail("nothing to export") end
  local ok = e:run_export()
  -- Released before the session closes: Ardour crashes if it outlives the session.
  e = nil
  collectgarbage()
  if not ok then common.fail("the export of " .. name .. " failed") end
end

return common
