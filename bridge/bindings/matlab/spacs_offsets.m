function s = spacs_offsets()
% SPACS_OFFSETS  The offset catalog: struct array with name, address, size, type, access, unit, description.
  s = spacs_mex('offsets');
end
