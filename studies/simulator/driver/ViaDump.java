// Own code: the simulator's REACH1 (as Object3d.tickBabble runs it) for given hand offsets; prints
// the via posture's arm and wrist angles and the wrist point. Input lines: "tilt_deg par_deg mer_deg".
import java.io.*;
public class ViaDump {
    public static void main(String[] a) throws Exception {
        DriverSetup ds = new DriverSetup();
        Hand h = ds.hand;
        Graspable obj = ds.obj;
        BufferedReader in = new BufferedReader(new FileReader(a[0]));
        PrintWriter out = new PrintWriter(new FileWriter(a[1]));
        String line;
        String[] labs = {"J1", "J2", "J3", "J4", "WRISTz", "WRISTx", "WRISTy"};
        while ((line = in.readLine()) != null) {
            line = line.trim(); if (line.isEmpty()) continue;
            String[] w = line.split("\\s+");
            ds.tilt(Double.parseDouble(w[0]));
            double par = Math.toRadians(Double.parseDouble(w[1])), mer = Math.toRadians(Double.parseDouble(w[2])), R = 400;
            h.setJointAngle(h.getJoint("J1"), -Math.PI / 2);
            h.setJointAngle(h.getJoint("J4"), 80 * Math.PI / 180);
            h.makeBabblePose();
            obj.reachoffset(new Point3d(R * Math.cos(par) * Math.sin(mer), R * Math.sin(par), -R * Math.cos(par) * Math.cos(mer)));
            obj.beforeAction();
            int tick = 0; boolean ok = false; double dis = 0;
            for (tick = 0; tick < 50; tick++) {
                dis = ds.reachTick();
                if (dis < Object3d.babbleZero) { ok = true; break; }
            }
            StringBuilder sb = new StringBuilder();
            for (String l : labs) sb.append(String.format(java.util.Locale.ROOT, "%.10f;", h.getJoint(l).beta));
            Point3d wp = h.getJoint("WRISTx").limb_pos;
            out.println(w[0] + "," + w[1] + "," + w[2] + "," + ok + "," + tick + "," + dis + "," + sb + "," + wp.x + ";" + wp.y + ";" + wp.z);
        }
        out.close();
        System.exit(0);
    }
}
