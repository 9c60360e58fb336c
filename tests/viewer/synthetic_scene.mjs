// A tiny scene in rcssserver3d's form (the same as tests/protocol/monitor_decoder_test.cpp's kFull): a
// light, a ball under a TRF, an agent (outer TRF -> AgentAspect TRF -> mesh TRF rotated (-90, 0, 180) ->
// naobody mesh).
export const FULL =
  '((FieldLength 30)(BallRadius 0.042)(play_modes BeforeKickOff KickOff_Left KickOff_Right PlayOn)(time 0)' +
  '(half 1)(score_left 0)(score_right 0)(play_mode 0)(team_left Test))(RSG 0 1)(' +
  '(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -10 10 10 1)(nd Light (setDiffuse 1 1 1 1)))' +
  '(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1 2 0.042 1)(nd StaticMesh (setVisible 1) (load models/soccerball.obj)' +
  ' (sSc 0.042 0.042 0.042)(resetMaterials soccerball_rcs-soccerball.png)))' +
  '(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 10 0 0 1)(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -3 0.5 0.38 1)' +
  '(nd TRF (SLT -1 3.82137e-15 8.74228e-08 -0 8.74228e-08 4.37114e-08 1 0 0 1 -4.37114e-08 0 0 0 0 1)' +
  '(nd StaticMesh (setVisible 1) (load models/naobody4.obj) (sSc 0.1 0.1 0.1)' +
  '(resetMaterials matNum7 matRight naowhite))))))';

// An update: play mode, score, the ball moved, the torso turned 90 degrees and lowered, its mesh hidden.
export const UPDATE =
  '((time 0.04)(play_mode 3)(score_left 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 4 -1 0.042 1)' +
  '(nd StaticMesh))(nd(nd (SLT 0 1 0 0 -1 0 0 0 0 0 1 0 -3 0.5 0.2 1)(nd(nd StaticMesh (setVisible 0))))))';

// An update that moves only the ball to (x, y, 0.042) at time t.
export function ballUpdate(t, x, y, extra = '') {
  return `((time ${t})${extra})(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 ${x} ${y} 0.042 1)(nd StaticMesh))(nd(nd(nd(nd StaticMesh)))))`;
}
