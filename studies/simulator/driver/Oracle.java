// Own code: the simulator's enclosure (GRASP1, as Object3d.tickBabble runs it), contact list and
// cost (Hand.contact) from given pre-grasp postures. Input lines: "tilt_deg label=rad ...".
import java.io.*;
public class Oracle {
    public static void main(String[] a) throws Exception {
        DriverSetup ds = new DriverSetup();
        Hand h = ds.hand;
        Graspable obj = ds.obj;
        double[][] f = {{1.0, 0.3362, 0.3024}, {0.8169, 0.2220}, {0.8169 * 0.9, 0.2220 * 0.85}};
        h.thumb.torque = f[0][0]; h.thumb.child[0].torque = f[0][1]; h.thumb.child[0].child[0].torque = f[0][2];
        h.index.torque = f[1][0]; h.index.child[0].torque = f[1][1];
        h.middle.torque = f[2][0]; h.middle.child[0].torque = f[2][1];
        h.ring.torque = f[2][0]; h.ring.child[0].torque = f[2][1];
        h.pinky.torque = f[2][0]; h.pinky.child[0].torque = f[2][1];
        double cR = 0.15;
        BufferedReader in = new BufferedReader(new FileReader(a[0]));
        PrintWriter out = new PrintWriter(new FileWriter(a[1]));
        String line; int n = 0;
        while ((line = in.readLine()) != null) {
            line = line.trim(); if (line.isEmpty()) continue;
            String[] w = line.split("\\s+");
            ds.tilt(Double.parseDouble(w[0]));
            ds.pose(w, 1);
            h.setHandFrame();
            h.root.unBlock();
            int encloseTime = 0, ct;
            do {
                ct = 0; encloseTime++;
                ct += h.collisionRotate(h.thumb, f[0][0] * cR, obj);
                ct += h.collisionRotate(h.thumb.child[0], f[0][1] * cR, obj);
                ct += h.collisionRotate(h.thumb.child[0].child[0], f[0][2] * cR, obj);
                ct += h.collisionRotate(h.index, f[1][0] * cR, obj);
                ct += h.collisionRotate(h.index.child[0], f[1][1] * cR, obj);
                ct += h.collisionRotate(h.middle, f[2][0] * cR, obj);
                ct += h.collisionRotate(h.middle.child[0], f[2][1] * cR, obj);
                h.collisionRotate(h.ring, f[2][0] * cR, obj);
                h.collisionRotate(h.ring.child[0], f[2][1] * cR, obj);
                h.collisionRotate(h.pinky, f[2][0] * cR, obj);
                h.collisionRotate(h.pinky.child[0], f[2][1] * cR, obj);
            } while (encloseTime < 40 && ct < 7);
            ContactList cl = h.contact(obj);
            StringBuilder sb = new StringBuilder();
            int palm = 0;
            for (int i = 0; i < cl.contc; i++) {
                ContactNode c = cl.clist[i];
                if (c.trueContact) sb.append(c.link.label).append(';'); else palm++;
            }
            if (palm > 0) sb.append("PALM;");
            double side = VA.inner(h.palmNormal, obj.objectCenter) + h.palmD;
            StringBuilder ang = new StringBuilder();
            String[] labs = {"INDEX1","INDEX2","MIDDLE1","MIDDLE2","RING1","RING2","PINKY1","PINKY2","THUMB","THUMBin","THUMB2","THUMB3"};
            for (String l : labs) ang.append(String.format(java.util.Locale.ROOT, "%.4f;", h.getJoint(l).beta));
            out.println(n + "," + cl.contc + "," + sb + "," + cl.graspCost + "," + encloseTime + "," + side + "," + ang);
            n++;
        }
        out.close();
        System.exit(0);
    }
}
