// Own code: the simulator's hand at given joint angles. Reads lines "label=angle_rad ..." from a file;
// for each posture prints every segment's joint and limb positions and the palm frame.
import java.io.*;
public class PoseDump {
    public static void main(String[] a) throws Exception {
        HV mainhv = new HV();
        HV.prepareHV(mainhv, new String[0]);
        mainhv.domoreHV();
        Hand h = (Hand) Mars.getObject("HAND");
        BufferedReader in = new BufferedReader(new FileReader(a[0]));
        PrintWriter out = new PrintWriter(new FileWriter(a[1]));
        String line; int k = 0;
        while ((line = in.readLine()) != null) {
            line = line.trim(); if (line.isEmpty()) continue;
            h.resetJoints();
            for (String w : line.split("\\s+")) {
                String[] kv = w.split("=");
                Segment s = h.getJoint(kv[0]);
                s.rotateJoint(Double.parseDouble(kv[1]));
            }
            h.setHandFrame();
            out.println("POSE " + k + " palmCenter " + h.palmCenter.str() + " palmNormal " + h.palmNormal.str());
            for (int i = 0; i < h.segc; i++) {
                Segment s = h.seg[i];
                out.println("SEG " + k + " " + s.label + " " + s.joint_pos.str() + " " + s.limb_pos.str());
            }
            k++;
        }
        out.close();
        System.exit(0);
    }
}
