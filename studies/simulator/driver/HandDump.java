// Own code: prints the simulator's hand segments in its babble start posture (zero angles).
public class HandDump {
    public static void main(String[] a) throws Exception {
        HV mainhv = new HV();
        HV.prepareHV(mainhv, new String[0]);
        mainhv.domoreHV();
        Hand h = (Hand) Mars.getObject("HAND");
        h.resetJoints();
        h.setHandFrame();
        System.out.println("DUMP palmCenter " + h.palmCenter.str() + " palmNormal " + h.palmNormal.str());
        for (int i = 0; i < h.segc; i++) {
            Segment s = h.seg[i];
            System.out.println("DUMP " + s.label + " j " + s.joint_pos.str() + " l " + s.limb_pos.str()
                + " ax " + (s.joint_axis == null ? "null" : s.joint_axis.str()) + " beta " + s.beta);
        }
        Object3d o = mainhv.getCurrentObject();
        System.out.println("DUMP object " + o.objectCenter.str());
        System.exit(0);
    }
}
