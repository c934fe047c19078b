function spacs_queue_write(h, key, value)
% SPACS_QUEUE_WRITE  Queue a write (SI by name, uint8 bytes by address) for the next spacs_process.
  spacs_mex('queue_write', h, key, value);
end
