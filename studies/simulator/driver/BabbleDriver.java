// Own code (ILGM project helper). Starts the simulator's objects exactly as HV.main does,
// then presses the BABBLE button (HV.doaction("BABBLE")) and stops after a target number
// of finished wrist-rotation trials or a wall-clock limit.
// usage: java BabbleDriver <outdir> <targetRotTrials> <maxSeconds> [seed-unused]
public class BabbleDriver {
    public static void main(String[] a) throws Exception {
        String out = a.length > 0 ? a[0] : ".";
        int target = a.length > 1 ? Integer.parseInt(a[1]) : 1000;
        int maxSec = a.length > 2 ? Integer.parseInt(a[2]) : 1800;
        BabbleLog.open(out);
        // --- what HV.main(String[]) does, with argv = {} (=> objects/erharm.seg) ---
        HV mainhv = new HV();
        HV.prepareHV(mainhv, new String[0]);
        mainhv.domoreHV();
        System.out.println("DRIVER: simulator up; object=" + mainhv.getCurrentObject().myname
                + " center=" + mainhv.getCurrentObject().objectCenter.str());
        Thread.sleep(2000);
        BabbleLog.t0 = System.currentTimeMillis();
        mainhv.doaction("BABBLE");
        long start = System.currentTimeMillis();
        while (true) {
            Thread.sleep(5000);
            System.out.println("DRIVER-STATUS " + BabbleLog.status());
            int done = BabbleLog.nRotCenter + BabbleLog.nRotTimeout + BabbleLog.nRotContact;
            if (done >= target || (System.currentTimeMillis() - start) / 1000 >= maxSec) break;
        }
        System.out.println("DRIVER-FINAL " + BabbleLog.status());
        BabbleLog.finish();
        System.exit(0);
    }
}
