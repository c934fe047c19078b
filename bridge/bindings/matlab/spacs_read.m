function v = spacs_read(h, key, size)
% SPACS_READ  Read one offset now (one batch).
%   theta_rad = spacs_read(h, 'pitch')            % catalog name: SI value
%   x = spacs_read(h, {'pitch', 'bank'})          % several names, one batch: column vector
%   bytes = spacs_read(h, hex2dec('02BC'), 4)     % raw address: uint8 row (IAS, knots*128)
  if nargin < 3
    v = spacs_mex('read', h, key);
  else
    v = spacs_mex('read', h, key, size);
  end
end
