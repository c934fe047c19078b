function spacs_close(h)
% SPACS_CLOSE  Close a connection opened by spacs_open.
  spacs_mex('close', h);
end
