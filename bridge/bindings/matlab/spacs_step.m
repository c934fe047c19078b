function spacs_step(h, k, names, values)
% SPACS_STEP  Write the commands of frame k and then its ack (0x66DC = k), in one batch.
%   spacs_step(h, k, {'elevator_input', 'aileron_input'}, [u_e u_a])
% Write 'axis_disconnect' among them at least every 10 s of sim time, or FSUIPC
% gives the axes back to the joystick (the scenario's pilot).
  if nargin < 3
    spacs_mex('step', h, k);
  else
    spacs_mex('step', h, k, names, values);
  end
end
