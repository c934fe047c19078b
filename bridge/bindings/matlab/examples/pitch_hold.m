function result = pitch_hold(uri, pitch_deg)
% PITCH_HOLD  A pitch and wings-level autopilot in MATLAB/Octave, flying spacs-plant in lockstep.
%   spacs-bridge --instance demo &
%   spacs-plant --mode lockstep --scenario herbst-case1 --duration-s 10 --fsuipc shm://demo &
%   octave --eval "addpath('PREFIX/share/spacs/matlab'); pitch_hold('shm://demo', 12)"
% Each frame: read attitude and rates (one batch), compute the elevator (PI on
% pitch with rate damping, from the trimmed surface position) and aileron
% (wings level) inputs, write them with the frame's ack (one batch). Runs until
% the plant's last frame; returns what it achieved.
  if nargin < 1, uri = ''; end
  K_THETA = 6.0; K_THETA_I = 4.0; K_Q = 2.0;   % normalised inputs: 1 = full travel
  K_PHI = 2.0; K_P = 0.4;                      % elevator + nose down, aileron + rolls left
  SETTLE_S = 2.0;
  DISCONNECT = 3;                              % 0x310A bits 0 and 1: elevator, aileron
  STOPPED = 16;                                % 0x66F2 bit 4: the plant's last frame
  reads = {'spacs_sim_time', 'spacs_sim_status', 'pitch', 'bank', 'pitch_rate', 'roll_rate', ...
           'elevator_indicator'};
  h = spacs_open(uri, 'pitch_hold.m');
  cleanup = onCleanup(@() spacs_close(h));
  k = 0; frames = 0; integral = 0; last_t = NaN; refreshed_t = -Inf;
  worst = 0; worst_bank = 0;
  while true
    k = spacs_wait_frame(h, k, 10);
    frames = frames + 1;
    x = spacs_read(h, reads);
    if frames == 1 && bitand(x(2), STOPPED)
      frames = 0; continue;                    % the last frame of an earlier run: wait for the next
    end
    t = x(1); theta = x(3); phi = x(4);
    if frames == 1
      if nargin < 2, theta_ref = theta; else, theta_ref = pitch_deg * pi / 180; end
      u_trim = x(7);
    end
    dt = 0; if ~isnan(last_t), dt = t - last_t; end
    last_t = t;
    err = theta - theta_ref;
    integral = max(-0.5, min(0.5, integral + err * dt));
    u_e = max(-1, min(1, u_trim + K_THETA * err + K_THETA_I * integral + K_Q * x(5)));
    u_a = max(-1, min(1, K_PHI * phi + K_P * x(6)));
    if t >= SETTLE_S
      worst = max(worst, abs(err)); worst_bank = max(worst_bank, abs(phi));
    end
    names = {'elevator_input', 'aileron_input'}; values = [u_e u_a];
    if t - refreshed_t >= 1.0                  % well inside FSUIPC's 10 s
      names{end + 1} = 'axis_disconnect'; values(end + 1) = DISCONNECT; refreshed_t = t;
    end
    spacs_step(h, k, names, values);
    if bitand(x(2), STOPPED), break; end
  end
  result = struct('frames', frames, 'last_frame', k, 'sim_time_s', t, ...
                  'max_pitch_error_deg', worst * 180 / pi, 'final_pitch_error_deg', err * 180 / pi, ...
                  'max_abs_bank_deg', worst_bank * 180 / pi, ...
                  'final_elevator_deflection_rad', spacs_read(h, 'elevator_deflection'), ...
                  'last_elevator_input', u_e);
end
