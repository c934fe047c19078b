classdef SpacsLockstep < matlab.System
% SPACSLOCKSTEP  Simulink MATLAB System block: one spacs-plant lockstep frame per block step.
%   UNTESTED: written against MATLAB's documented matlab.System API; only
%   MATLAB with Simulink can run it (GNU Octave has no matlab.System), and
%   none was available where spacs is tested. spacs_mex, which it calls, is
%   tested under Octave.
%
%   In a model with a fixed-step discrete solver (step = the plant's dt),
%   drop a "MATLAB System" block, set its System object to SpacsLockstep,
%   and wire: input u = commands (one value per CommandNames entry), output
%   y = state (one value per StateNames entry). Each step waits for the next
%   frame, outputs its state and sends u with that frame's ack. Simulate in
%   "Interpreted execution" mode (the block calls a MEX file).
  properties (Nontunable)
    Uri = 'shm://default'
    StateNames = {'pitch', 'bank', 'pitch_rate', 'roll_rate'}
    CommandNames = {'elevator_input', 'aileron_input'}
    DisconnectBits = 3                  % 0x310A: elevator and aileron
    TimeoutS = 10
  end
  properties (Access = private)
    Handle = 0
    Frame = 0
    Step = 0
  end
  methods (Access = protected)
    function setupImpl(obj)
      obj.Handle = spacs_open(obj.Uri, 'simulink');
      obj.Frame = 0;
      obj.Step = 0;
    end
    function y = stepImpl(obj, u)
      % The state of frame k is this step's output; u (computed by the model
      % from the previous output) answers the previous frame, so the loop
      % carries one frame of delay, as a Simulink algebraic-loop breaker must.
      if obj.Frame > 0
        names = obj.CommandNames; values = reshape(double(u), 1, []);
        if mod(obj.Step, 1000) == 1       % every 1000 frames, well inside 10 s
          names{end + 1} = 'axis_disconnect'; values(end + 1) = obj.DisconnectBits;
        end
        spacs_step(obj.Handle, obj.Frame, names, values);
      end
      obj.Frame = spacs_wait_frame(obj.Handle, obj.Frame, obj.TimeoutS);
      obj.Step = obj.Step + 1;
      y = spacs_read(obj.Handle, obj.StateNames);
    end
    function releaseImpl(obj)
      if obj.Handle ~= 0
        spacs_close(obj.Handle);
        obj.Handle = 0;
      end
    end
    function n = getNumInputsImpl(~), n = 1; end
    function n = getNumOutputsImpl(~), n = 1; end
    function s = getOutputSizeImpl(obj), s = [numel(obj.StateNames) 1]; end
    function t = getOutputDataTypeImpl(~), t = 'double'; end
    function c = isOutputComplexImpl(~), c = false; end
    function f = isOutputFixedSizeImpl(~), f = true; end
  end
end
