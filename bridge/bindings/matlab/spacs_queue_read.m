function i = spacs_queue_read(h, key, size)
% SPACS_QUEUE_READ  Queue a read for the next spacs_process; i is its index in the result cell.
  if nargin < 3
    i = spacs_mex('queue_read', h, key);
  else
    i = spacs_mex('queue_read', h, key, size);
  end
end
