function spacs_write(h, key, value)
% SPACS_WRITE  Write offsets now (one batch).
%   spacs_write(h, 'elevator_input', -0.1)                        % SI (+ nose down)
%   spacs_write(h, {'elevator_input', 'aileron_input'}, [0 0.1])  % one batch
%   spacs_write(h, hex2dec('0BB2'), typecast(int16(-1638), 'uint8'))  % raw bytes
  spacs_mex('write', h, key, value);
end
