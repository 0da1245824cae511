// Own code (ILGM project helper, not part of the simulator): passive logger called from
// four one-line hooks inserted into a LOCAL copy of Object3d.java (see instrument.py).
// It only reads simulator state; it never changes it.
import java.io.*;
import java.util.*;

public class BabbleLog {
    static PrintWriter att, scor, via;
    static long t0 = System.currentTimeMillis();
    // counters
    static int nVia = 0, nViaMissed = 0, nViaReached = 0;
    static int nRot = 0, nRotContact = 0, nRotCenter = 0, nRotTimeout = 0;
    static int nScor = 0, nFirstScor = 0;
    // current state
    static int viaId = -1, rotId = -1, scorIdx = 0;
    static String viaInfo = "";
    static String rotInfo = "";
    static boolean rotOpen = false, graspOpen = false;
    static double viaReachDis = -1; static int viaReachTicks = -1;
    static int r2ticks = -1; static double r2dis = -1; static String r2seg = "";

    static synchronized void open(String dir) throws IOException {
        att = new PrintWriter(new FileWriter(dir + "/attempts_raw.csv"));
        scor = new PrintWriter(new FileWriter(dir + "/scorings.csv"));
        via = new PrintWriter(new FileWriter(dir + "/via.csv"));
        via.println("via_id,t_ms,tilt_deg,obj_x,obj_y,obj_z,offset_popix,off_par_deg,off_mer_deg,off_rad,off_x,off_y,off_z,outcome,reach1_ticks,reach1_final_err");
        att.println("attempt_id,kind,via_id,rot_in_via,t_ms,tilt_deg,off_par_deg,off_mer_deg,off_rad,rot_popix,bank_deg,tilt_cmd_deg,heading_deg,wristz_deg,wristx_deg,outcome,reach2_ticks,reach2_final_err,n_scorings,first_contc,first_palm,first_finger_contacts,first_cost,first_reward,first_positive,first_contacts,first_palm_side,first_palm_dist,first_netF,first_netT,first_slip,first_wristz_deg,first_wristx_deg,reach2_collision_segment");
        scor.println("attempt_id,scoring_idx,t_ms,contc,palm,finger_contacts,cost,reward,contacts");
        flushAll();
    }
    static void flushAll() { att.flush(); scor.flush(); via.flush(); }
    static double deg(double r) { return r * 180.0 / Math.PI; }
    static long t() { return System.currentTimeMillis() - t0; }

    // state of the attempt row being filled
    static String pendingRow = null; static final String EMPTY_FIRST = ",,,,,,,,,,,,,,"; static String firstScoringCols = EMPTY_FIRST;
    static int nScorThis = 0;

    // hook 1: end of Object3d.newBabbleAttempt_init(): a new via point (hand offset) has been drawn
    static synchronized void plan(Object3d o) {
        closeRot();
        viaId++; nVia++;
        MotorPlan mp = o.mp; Graspable g = o.obj;
        viaInfo = String.format(Locale.ROOT, "%.3f,%.3f,%.3f,%.3f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f",
                deg(g.tilt.z), g.objectCenter.x, g.objectCenter.y, g.objectCenter.z,
                mp.offsetPOPIX, deg(mp.offpar), deg(mp.offmer), mp.offrad,
                mp.reachOffset.x, mp.reachOffset.y, mp.reachOffset.z);
        rotInViaCount = 0;
    }
    static int rotInViaCount = 0;

    // hook 3: start of Object3d.chmod(newstat)
    static synchronized void chmod(Object3d o, int st) {
        if (st == Object3d.babble_REACH1OK) {
            nViaReached++;
            via.println(viaId + "," + t() + "," + viaInfo + ",reached," + o.ntick + "," + String.format(Locale.ROOT, "%.4f", o.dis));
            via.flush();
        } else if (st == Object3d.babble_REACH1FAIL) {
            nViaMissed++;
            via.println(viaId + "," + t() + "," + viaInfo + ",missed," + o.ntick + "," + String.format(Locale.ROOT, "%.4f", o.dis));
            via.flush();
            // a via-point miss is also written as an attempt row (no wrist rotation is ever tried)
            rotId++;
            String[] v = viaInfo.split(",");
            att.println(rotId + ",via_missed," + viaId + ",0," + t() + "," + v[0] + "," + v[5] + "," + v[6] + "," + v[7]
                    + ",,,,,,,via_missed," + o.ntick + "," + String.format(Locale.ROOT, "%.4f", o.dis) + ",0" + ",,,,,,,,,,,,,,,");
            att.flush();
        } else if (st == Object3d.babble_REACH2FAIL) {
            if (o.dis < Object3d.babbleZero) { nRotCenter++; finishRot("center_no_contact", o); }
            else { nRotTimeout++; finishRot("timeout_no_contact", o); }
        } else if (st == Object3d.babble_REACH2OK) {
            nRotContact++;
            r2ticks = o.ntick; r2dis = o.dis; r2seg = collSeg;
            graspOpen = true; nScorThis = 0; firstScoringCols = EMPTY_FIRST;
        } else if (st == Object3d.babble_GRASPOK) {
            // scoring happens inside (hook 4); GRASPOK may repeat (babble_succ%30 rule)
        }
    }

    static void finishRot(String outcome, Object3d o) {
        if (!rotOpen) return;
        att.println(pendingRow + "," + outcome + "," + o.ntick + "," + String.format(Locale.ROOT, "%.4f", o.dis) + ",0" + ",,,,,,,,,,,,,,,");
        att.flush();
        rotOpen = false; graspOpen = false;
    }
    static void closeRot() {
        if (rotOpen && graspOpen) {
            att.println(pendingRow + ",contact," + r2ticks + "," + String.format(Locale.ROOT, "%.4f", r2dis) + "," + nScorThis + firstScoringCols + "," + r2seg);
            att.flush();
        }
        rotOpen = false; graspOpen = false;
    }

    // hook 2: REACH2 start in tickBabble, after pickNoisyRotation + wrist set
    static synchronized void rotation(Object3d o) {
        closeRot();
        rotId++; nRot++; rotInViaCount++;
        MotorPlan mp = o.mp; Hand h = (Hand) o;
        String[] v = viaInfo.split(",");
        pendingRow = rotId + ",rot_trial," + viaId + "," + rotInViaCount + "," + t() + "," + v[0] + "," + v[5] + "," + v[6] + "," + v[7] + ","
                + mp.rotationPOPIX + "," + String.format(Locale.ROOT, "%.3f,%.3f,%.3f,%.3f,%.3f",
                deg(mp.bank), deg(mp.tilt), deg(mp.heading), deg(h.wristz.beta), deg(h.wristx.beta));
        rotOpen = true; graspOpen = false;
    }

    // hook 5: first segment found inside the object when REACH2 detects the collision
    static String collSeg = "";
    static synchronized void collision(Object3d o) {
        collSeg = "?";
        Graspable g = o.obj;
        for (int i = 0; i < o.segc; i++) {
            Segment sg = o.seg[i];
            if (g.inside(sg.limb_pos) || g.inside(VA.center(sg.limb_pos, sg.joint_pos))) { collSeg = sg.label; break; }
        }
    }

    // hook 4: in Object3d.reinforceGrasp just before reinforceAll
    static synchronized void grasp(Object3d o, Hand h, ContactList CL, double cost, double reward) {
        nScor++;
        int palm = 0; StringBuilder sb = new StringBuilder();
        for (int i = 0; i < CL.contc; i++) {
            ContactNode n = CL.clist[i];
            if (!n.trueContact) { palm++; sb.append("PALM"); } else sb.append(n.link.label);
            if (i < CL.contc - 1) sb.append(";");
        }
        int fing = CL.contc - palm;
        double side = VA.inner(h.palmNormal, o.obj.objectCenter) + h.palmD;
        // palm-to-object distance as computed in Hand.contact (recomputed here, read-only)
        double pd = -1;
        if (side > 0) {
            Point3d[] PN = new Point3d[13]; Plane[] PL = new Plane[13];
            int k = o.obj.lineIntersection(o.obj.objectCenter, h.palmNormal, PL, PN);
            if (k == 1) pd = VA.dist(PN[0], h.palmCenter);
            else if (k >= 2) pd = Math.min(VA.dist(PN[0], h.palmCenter), VA.dist(PN[1], h.palmCenter));
        }
        String costs = (cost >= 1e19) ? String.format(Locale.ROOT, "%.3g", cost) : String.format(Locale.ROOT, "%.6f", cost);
        scor.println(rotId + "," + nScorThis + "," + t() + "," + CL.contc + "," + palm + "," + fing + "," + costs + ","
                + String.format(Locale.ROOT, "%.6f", reward) + "," + sb);
        scor.flush();
        if (nScorThis == 0) {
            nFirstScor++;
            firstScoringCols = "," + CL.contc + "," + palm + "," + fing + "," + costs + "," + String.format(Locale.ROOT, "%.6f", reward)
                    + "," + (reward > 0 ? 1 : 0) + "," + sb + "," + String.format(Locale.ROOT, "%.4f", side) + ","
                    + String.format(Locale.ROOT, "%.3f", pd) + "," + String.format(Locale.ROOT, "%.5f,%.5f,%.5f",
                    VA.norm(CL.netForce), VA.norm(CL.netTorque), CL.slip)
                    + String.format(Locale.ROOT, ",%.3f,%.3f", deg(h.wristz.beta), deg(h.wristx.beta));
        }
        nScorThis++;
    }

    static synchronized String status() {
        return "t=" + t() / 1000 + "s via=" + nVia + " viaMissed=" + nViaMissed + " viaReached=" + nViaReached
                + " rot=" + nRot + " contact=" + nRotContact + " center=" + nRotCenter + " timeout=" + nRotTimeout
                + " scorings=" + nScor + " first=" + nFirstScor;
    }
    static synchronized void finish() { closeRot(); flushAll(); }
}
