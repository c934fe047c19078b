function c = spacs_process(h)
% SPACS_PROCESS  Send the queued reads and writes as one batch; c{i} answers the i-th queued read.
  c = spacs_mex('process', h);
end
