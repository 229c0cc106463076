// SpyTableProbe — a Java agent for the lcm-spy test (tools/tests/test_spy.py).
//
// Loaded into lcm-spy's own JVM with -javaagent (through the launcher's LCM_JVM_OPT), it reads
// lcm-spy's channel table the way the window shows it: every POLL_MS it finds, on the Swing
// event thread, the showing JTable whose first two columns are "Channel" and "Type", and
// whenever the table's (channel, type) rows change it prints them to stdout, one line each:
//
//     spy-table: <channel>\t<type shown>\t<messages received>
//     spy-table-end: <rows>
//
// The type column holds the decoded type's class name (e.g. "sensor_frame_t") when lcm-spy
// found the type on its classpath, and "?? <fingerprint>" when it did not. The agent only
// reads; it changes nothing in lcm-spy.
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.lang.instrument.Instrumentation;
import java.util.ArrayList;
import java.util.List;
import javax.swing.JTable;
import javax.swing.SwingUtilities;

public final class SpyTableProbe {
    private static final long POLL_MS = 200;

    private SpyTableProbe() {}

    public static void premain(String args, Instrumentation inst) {
        Thread t = new Thread(SpyTableProbe::poll, "spy-table-probe");
        t.setDaemon(true);
        t.start();
    }

    private static void poll() {
        String last = "";
        while (true) {
            try {
                Thread.sleep(POLL_MS);
                final List<String[]> rows = new ArrayList<>();
                SwingUtilities.invokeAndWait(() -> readTable(rows));
                // Only the message counts change as traffic flows: rows are printed when one
                // appears or its type changes, not on every message.
                StringBuilder key = new StringBuilder();
                for (String[] r : rows) {
                    key.append(r[0]).append('\t').append(r[1]).append('\n');
                }
                if (!rows.isEmpty() && !key.toString().equals(last)) {
                    StringBuilder out = new StringBuilder();
                    for (String[] r : rows) {
                        out.append("spy-table: ").append(r[0]).append('\t').append(r[1])
                           .append('\t').append(r[2]).append('\n');
                    }
                    out.append("spy-table-end: ").append(rows.size()).append('\n');
                    System.out.print(out);
                    System.out.flush();
                    last = key.toString();
                }
            } catch (InterruptedException e) {
                return;
            } catch (Exception e) {
                System.out.println("spy-table-error: " + e);
                System.out.flush();
            }
        }
    }

    private static void readTable(List<String[]> rows) {
        for (Frame f : Frame.getFrames()) {
            JTable table = find(f);
            if (table == null || !table.isShowing()) {
                continue;
            }
            for (int r = 0; r < table.getRowCount(); r++) {
                rows.add(new String[] {String.valueOf(table.getValueAt(r, 0)),
                                       String.valueOf(table.getValueAt(r, 1)),
                                       String.valueOf(table.getValueAt(r, 2))});
            }
            return;
        }
    }

    private static JTable find(Component c) {
        if (c instanceof JTable) {
            JTable t = (JTable) c;
            if (t.getColumnCount() >= 3 && "Channel".equals(t.getColumnName(0))
                    && "Type".equals(t.getColumnName(1))) {
                return t;
            }
        }
        if (c instanceof Container) {
            for (Component child : ((Container) c).getComponents()) {
                JTable t = find(child);
                if (t != null) {
                    return t;
                }
            }
        }
        return null;
    }
}
