// Own code: what our drivers share. Starts the simulator's objects as HV.main does (argv = {}),
// hands the hand its object, and tilts the bar as the babbling's affordance units do.
public class DriverSetup {
    final HV hv;
    final Hand hand;
    final Graspable obj;
    final Motor motor;
    private final java.util.HashMap<Long, Integer> unitOf = new java.util.HashMap<>();
    private long tilt = Long.MIN_VALUE;

    DriverSetup() throws Exception {
        hv = new HV();
        HV.prepareHV(hv, new String[0]);
        hv.domoreHV();
        hand = (Hand) Mars.getObject("HAND");
        obj = hv.getCurrentObject();
        hand.obj = obj;
        motor = new Motor();
        HV.self.mcirc = motor;
        for (int k = 0; k < motor.affordance.layersize; k++) {
            motor.updateObjectAxis(Motor.convertInput(motor.affordance.pref_value(k)));
            unitOf.put(Math.round(motor.lasttilt_deg), k);
        }
    }

    /** The bar at this tilt (degrees), as `Motor.nextRandomInput` sets it. */
    void tilt(double deg) {
        long t = Math.round(deg);
        if (t != tilt) {
            motor.updateObjectAxis(Motor.convertInput(motor.affordance.pref_value(unitOf.get(t))));
            tilt = t;
        }
    }

    /** The hand at the given joint angles ("label=rad" words from index `from` on). */
    void pose(String[] words, int from) {
        hand.resetJoints();
        for (int i = from; i < words.length; i++) {
            String[] kv = words[i].split("=");
            hand.getJoint(kv[0]).rotateJoint(Double.parseDouble(kv[1]));
        }
    }
}
