// Own code: what our drivers share. Starts the simulator's objects as HV.main does (argv = {}),
// hands the hand its object, and tilts the bar as the babbling's affordance units do.
public class DriverSetup {
    final HV hv;
    final Hand hand;
    final Graspable obj;
    final Motor motor;
    private final java.util.HashMap<Long, Integer> unitOf = new java.util.HashMap<>();
    private long tilt = Long.MIN_VALUE;
    private final java.lang.reflect.Method jt;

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
        jt = Object3d.class.getDeclaredMethod("jacobianTranspose", int.class, double.class);
        jt.setAccessible(true);
    }

    /** One tick of the babbling's reach (REACH1 and REACH2 alike): the error to the current
     * target, then `Object3d.jacobianTranspose(5, 1.2 rate)` at the rate the tick computes. */
    double reachTick() throws Exception {
        double dis = obj.reach_error();
        double rate = (Elib.cube(dis / 50) + 10) * obj.BASERATE;
        if (rate > obj.RATE_TH) rate = obj.RATE_TH;
        jt.invoke(hand, 5, 1.2 * rate);
        return dis;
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
