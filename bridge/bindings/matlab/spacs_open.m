function h = spacs_open(uri, name, role, timeout_s)
% SPACS_OPEN  Open an FSUIPC connection (spacs-bridge, local host, tcp) and run the Open handshake.
%   h = spacs_open()                          % $SPACS_FSUIPC or shm://default
%   h = spacs_open('shm://demo', 'my-autopilot')
%   h = spacs_open('local://t', 'plant', 'simulator')   % role 'simulator' may write state offsets
% Error identifiers: spacs:FSUIPC_ERR_NOFS (no live host within timeout_s, default 1.5 s), ...
  if nargin < 1, uri = ''; end
  if nargin < 2, name = 'matlab'; end
  if nargin < 3, role = 'client'; end
  if nargin < 4, timeout_s = 1.5; end
  h = spacs_mex('open', uri, name, role, timeout_s);
end
