# Own code: creates src_instr/ = copy of src/ with five one-line logging hooks in Object3d.java.
# Hooks only call the driver's BabbleLog (read-only). Insertion points are found by short markers.
import shutil, os, sys
root = sys.argv[1] if len(sys.argv) > 1 else '/tmp/mns'
src, dst = os.path.join(root, 'src'), os.path.join(root, 'src_instr')
shutil.rmtree(dst, ignore_errors=True); shutil.copytree(src, dst)
p = os.path.join(dst, 'Object3d.java')
L = open(p, encoding='utf-8').read().split('\n')
def find(marker, start=0):
    for i in range(start, len(L)):
        if marker in L[i]: return i
    raise SystemExit('marker not found: ' + marker)
ins = []  # (index to insert after, text)
# 1) end of newBabbleAttempt_init(): a new via point / hand offset has been drawn
i = find('void newBabbleAttempt_init()'); i = find('infoRate=10;', i)
ins.append((i, '        BabbleLog.plan(this); // LOCAL HOOK 1'))
# 2) REACH2 start in tickBabble(): after the random wrist rotation has been picked and applied
i = find('pickNoisyRotation(mp,rotRandomness);'); i = find('h.wristx', i)
ins.append((i, '                    BabbleLog.rotation(this); // LOCAL HOOK 2'))
# 5) REACH2 in tickBabble(): a segment was found inside the object (line after the opening brace)
t = find('public void tickBabble()'); i = find('segmentCollision(obj);', t); i = find('{', i)
ins.append((i, '                    BabbleLog.collision(this); // LOCAL HOOK 5'))
# 3) first statement of chmod(newstat)
i = find('public void chmod(int newstat)'); i = find('{', i)
ins.append((i, '        BabbleLog.chmod(this,newstat); // LOCAL HOOK 3'))
# 4) reinforceGrasp(): just before the weights are updated
r = find('public Point3d reinforceGrasp('); i = find('PDFGRASP', r)
ins.append((i - 1, '        BabbleLog.grasp(this,h,CL,cost,reward); // LOCAL HOOK 4'))
for i, t in sorted(ins, reverse=True): L.insert(i + 1, t)
open(p, 'w', encoding='utf-8').write('\n'.join(L))
print('instrumented', p, 'with', len(ins), 'hooks')
