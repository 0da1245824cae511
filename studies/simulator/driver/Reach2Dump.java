// Own code: the simulator's REACH2 (as Object3d.tickBabble runs it, fingerRate 0) from given via
// postures and wrist commands. Input lines: "tilt_deg bank_rad tilt_rad label=rad ..." (the via posture).
// Prints the posture it ends at (as labels), the ticks, whether the back-off went past w = 1, and the
// segment whose point was inside at the first collision.
import java.io.*;
public class Reach2Dump {
    public static void main(String[] a) throws Exception {
        DriverSetup ds = new DriverSetup();
        Hand h = ds.hand;
        Graspable obj = ds.obj;
        BufferedReader in = new BufferedReader(new FileReader(a[0]));
        PrintWriter out = new PrintWriter(new FileWriter(a[1]));
        String line;
        String[] labs = {"J1","J2","J3","J4","WRISTz","WRISTx","WRISTy","INDEX1","INDEX2","MIDDLE1","MIDDLE2","RING1","RING2","PINKY1","PINKY2","THUMB","THUMBin","THUMB2","THUMB3"};
        double[] lastOK = new double[h.segc];
        while ((line = in.readLine()) != null) {
            line = line.trim(); if (line.isEmpty()) continue;
            String[] w = line.split("\\s+");
            ds.tilt(Double.parseDouble(w[0]));
            ds.pose(w, 3);
            h.storeAngles(lastOK);
            h.constrainedRotate(h.wristz, Double.parseDouble(w[1]) - h.wristz.beta);
            h.constrainedRotate(h.wristx, Double.parseDouble(w[2]) - h.wristx.beta);
            obj.reachoffsetByName("MIDDLE0");
            obj.beforeAction();
            int tick; String outcome = "timeout"; boolean past = false; double dis = 0;
            for (tick = 0; ; tick++) {
                dis = ds.reachTick();
                if (dis < Object3d.babbleZero) { outcome = "center"; break; }
                if (tick >= 80 / 5) { outcome = "timeout"; break; }
                double colv = h.segmentCollision(obj);
                if (colv > 0) {
                    double ww = 0, newc;
                    do { ww += 0.05; h.weighted_restoreAngles(lastOK, ww); newc = h.segmentCollision(obj); } while (newc > 0);
                    past = ww > 1.0 + 1e-9;
                    outcome = "contact";
                    break;
                } else h.storeAngles(lastOK);
            }
            StringBuilder sb = new StringBuilder();
            for (String l : labs) sb.append(l).append('=').append(String.format(java.util.Locale.ROOT, "%.10f", h.getJoint(l).beta)).append(' ');
            h.setHandFrame();
            double side = VA.inner(h.palmNormal, obj.objectCenter) + h.palmD;
            out.println(outcome + "," + tick + "," + past + "," + side + "," + sb.toString().trim());
        }
        out.close();
        System.exit(0);
    }
}
