function k = spacs_wait_frame(h, last_seen, timeout_s)
% SPACS_WAIT_FRAME  Wait until spacs-plant (--mode lockstep) publishes a frame after last_seen.
%   k = spacs_wait_frame(h, k)   % the frame number (doorbell 0x66D8); error spacs:FSUIPC_ERR_TIMEOUT
% Answer every frame with spacs_step(h, k, names, values).
  if nargin < 2, last_seen = 0; end
  if nargin < 3, timeout_s = 10; end
  k = spacs_mex('wait_frame', h, last_seen, timeout_s);
end
