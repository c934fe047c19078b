% spacs_mex under Octave: values against FSUIPC's documented encodings through
% the in-process local host (a simulator-role handle writes the state as
% spacs-plant would, a client handle reads it), batches, lockstep calls, errors.
% Run by ctest (octave_mex_roundtrip) with the build's matlab/ on the path.
1;
function expect_error(id, pattern, f)
  try
    f();
  catch err
    assert(strcmp(err.identifier, id), 'identifier %s, wanted %s (%s)', err.identifier, id, err.message);
    assert(~isempty(strfind(err.message, pattern)), 'message "%s" lacks "%s"', err.message, pattern);
    return;
  end
  error('no error raised, wanted %s', id);
end

KT_TO_MPS = 1852 / 3600;                 % 1 knot, exactly
uri = sprintf('local://octave-%d', getpid());
sim = spacs_open(uri, 'octave-plant', 'simulator');
fs = spacs_open(uri, 'octave-controller');

% 0x02BC indicated airspeed: knots*128 (S32).
spacs_write(sim, 'indicated_airspeed', 100.0);
raw = typecast(spacs_read(fs, hex2dec('02BC'), 4), 'int32');
assert(raw == round(100 / KT_TO_MPS * 128), 'IAS raw %d', raw);
assert(abs(spacs_read(fs, 'indicated_airspeed') - 100) <= KT_TO_MPS / 256);

% 0x0578 pitch: degrees*2^32/360, negative = nose up; SI + nose up.
spacs_write(sim, hex2dec('0578'), typecast(int32(-round(5 / 360 * 2^32)), 'uint8'));
assert(abs(spacs_read(fs, 'pitch') - 5 * pi / 180) <= 2 * pi / 2^32);

% 0x0BB2 elevator input: S16, 16383 = full push; written as a client.
spacs_write(fs, 'elevator_input', 0.25);
assert(typecast(spacs_read(fs, hex2dec('0BB2'), 2), 'int16') == round(0.25 * 16383));

% A client's write to a read-only state offset is accepted and ignored, as FSUIPC does.
spacs_write(fs, 'indicated_airspeed', 50);
assert(abs(spacs_read(fs, 'indicated_airspeed') - 100) < 0.01);

% One batch: queued reads answer in order; cell reads and writes.
assert(spacs_queue_read(fs, 'indicated_airspeed') == 1);
spacs_queue_write(fs, 'aileron_input', 0.5);     % SI + rolls left: FSUIPC raw negative
assert(spacs_queue_read(fs, hex2dec('0BB6'), 2) == 2);
c = spacs_process(fs);
assert(abs(c{1} - 100) < 0.01);
assert(typecast(c{2}, 'int16') == -round(0.5 * 16383));
spacs_write(fs, {'elevator_input', 'aileron_input'}, [-0.5 0]);
x = spacs_read(fs, {'elevator_input', 'aileron_input'});
assert(isequal(size(x), [2 1]) && round(x(1) * 16383) == round(-0.5 * 16383) && x(2) == 0);

% Text and the version block of the SDK's handshake.
spacs_write(sim, hex2dec('3D00'), uint8([double('Su-30MKA') zeros(1, 248)]));
assert(strcmp(spacs_read(fs, 'aircraft_title'), 'Su-30MKA'));
assert(spacs_read(fs, 'fsuipc_version') >= hex2dec('19980005'));

% Lockstep calls: a frame published by the simulator handle, answered with the ack last.
spacs_write(sim, {'spacs_sim_time', 'spacs_lockstep_frame'}, [0.0 1]);
k = spacs_wait_frame(fs, 0, 1);
assert(k == 1);
spacs_step(fs, k, {'elevator_input', 'axis_disconnect'}, [0.1 1]);
assert(spacs_read(sim, 'spacs_lockstep_ack') == 1);
assert(round(spacs_read(sim, 'elevator_input') * 16383) == round(0.1 * 16383));
assert(spacs_read(sim, 'spacs_axis_disconnect_writes') == 1);  % the host counts 0x310A writes
expect_error('spacs:FSUIPC_ERR_TIMEOUT', 'still 1', @() spacs_wait_frame(fs, 1, 0.2));

% The catalog.
cat = spacs_offsets();
i = find(strcmp({cat.name}, 'indicated_airspeed'));
assert(numel(i) == 1 && cat(i).address == hex2dec('02BC') && cat(i).size == 4 && strcmp(cat(i).unit, 'm/s'));

% Errors name what was wrong.
expect_error('spacs:unknownName', 'pitchh', @() spacs_read(fs, 'pitchh'));
expect_error('spacs:badArgument', 'outside the FSUIPC offset space', @() spacs_read(fs, 65536, 1));
expect_error('spacs:badArgument', 'no catalog entry starts at 0x0001', @() spacs_read(fs, 1));
expect_error('spacs:badArgument', 'must be finite', @() spacs_write(fs, 'elevator_input', NaN));
expect_error('spacs:badArgument', 'uint8', @() spacs_write(fs, hex2dec('0BB2'), 5));
expect_error('spacs:FSUIPC_ERR_NODATA', 'process', @() spacs_process(fs));
expect_error('spacs:FSUIPC_ERR_NOFS', 'FSUIPC_ERR_NOFS', @() spacs_open(sprintf('shm://octave-nobody-%d', getpid())));
expect_error('spacs:badArgument', 'unknown command', @() spacs_mex('fly'));

spacs_close(fs);
expect_error('spacs:badHandle', 'no open spacs connection', @() spacs_read(fs, 'pitch'));
spacs_close(sim);
printf('octave_mex_roundtrip: all checks passed\n');
